// Scene settings: every tunable of the model as plain structs with defaults.
//
// The defaults are the seed's scene (W = 10, k_n = 1, gamma = 1, radii N(0.5,
// 0.1) truncated to [0.2241, 0.7402], relaxation to a mean kinetic energy of
// 1e-6, compression in steps of 0.01 in nu). Settings::validate() returns every
// problem in words, each naming the key, the value and the fix; nothing here
// throws, so the GUI can validate a copy before it sends it.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "granular/enum_names.hpp"
#include "granular/fire_parameters.hpp"
#include "granular/step_scheme.hpp"
#include "granular/trajectory_format.hpp"

namespace granular {

// Limits stated once: the scene file's reader, Settings::validate, the messages and
// the reference (docs/scene_reference.md) take them from here.
inline constexpr int kMaxGrains = 10'000'000;  // grains.count
inline constexpr int kMaxThreads = 256;        // engine.threads, --threads

enum class Boundary { RoughWalls, Periodic };
// DampingVelocity, ContactOnset: granular/step_scheme.hpp (the core step reads them).
enum class CompressionMode { Jump, Affine };
enum class StepUnit { PackingFraction, WallDisplacement };
enum class MassRule { Area, SeedLinear };
// How a compressed packing is brought to rest (protocol.relaxation; relaxation.hpp).
enum class Relaxation {
  Dashpot,      // the seed's: molecular dynamics, the dashpots dissipate
  Fire,         // FIRE (Bitzek et al. 2006) on the springs; fire.hpp
  DashpotFire,  // the seed's MD down to the kinetic threshold, then FIRE to rest
};
// What counts as relaxed (protocol.rest; rest.hpp).
enum class RestCriterion {
  Certified,  // kinetic threshold and force balance (protocol.force_tolerance)
  Kinetic,    // the seed's literal criterion: the kinetic threshold alone
};

struct RadiusDistribution {
  double mean = 0.5;  // docs/physics.md, Grains
  double sd = 0.1;
  double min = 0.2241;  // draws outside [min, max] are redrawn
  double max = 0.7402;
  std::uint64_t seed = 1;
};

struct GrainSettings {
  int count = 100;                    // the seed gives no N; see assets/scenes/seed.toml
  std::string initial_configuration;  // CSV path; when set, count and radii are ignored
  RadiusDistribution radii;
  // m_i = (R_i / Rbar)^2 (Area) or the seed's literal R_i / Rbar^2 (SeedLinear);
  // docs/physics.md, Grains: Area is what "a grain of mean radius has mass 1" means.
  MassRule mass_rule = MassRule::Area;
  double placement_packing = 0.45;  // nu of the random non-overlapping start
};

struct ContactSettings {
  double k_n = 1.0;      // the unit of stiffness
  double gamma_n = 1.0;  // seed gamma_1; gamma_2 = 1.5
  bool non_attractive = false;  // clamp |F| >= 0 at the end of a contact
};

struct TimeStepSettings {
  double dt = 0.0;            // absolute; 0 means: use dt_fraction
  double dt_fraction = 0.02;  // of t_col of the smallest pair in the scene
  DampingVelocity damping_velocity = DampingVelocity::HalfStep;
  ContactOnset contact_onset = ContactOnset::Step;
};

struct BoxSettings {
  Boundary boundary = Boundary::RoughWalls;
  double width = 10.0;        // W (docs/physics.md, Boundaries)
  double wall_spacing = 1.0;  // centre distance of wall particles
  double wall_radius = 0.5;   // wall particles have the mean radius...
  double wall_mass = 1.0;     // ...and the mean mass
  double bulk_margin = 2.0;   // nu_bulk is measured this far from each wall's surface
  double aspect = 1.0;        // unused: must be 1 (setting_specs.cpp says why)
};

// FireParameters: granular/fire_parameters.hpp (fire.hpp reads them).

struct ProtocolSettings {
  CompressionMode mode = CompressionMode::Jump;
  StepUnit step_unit = StepUnit::PackingFraction;
  double step = 0.01;  // in nu, or a wall displacement in x0
  double nu_start = 0.75;
  double nu_end = 0.90;
  double relaxation_threshold = 1e-6;  // mean kinetic energy per free grain
  long long max_relax_steps = 2'000'000;
  // A recorded state is at rest (rest.hpp): the kinetic threshold and, unless
  // rest = Kinetic, |net force| / mean contact force and the wall pressures'
  // mismatch at or below force_tolerance.
  RestCriterion rest = RestCriterion::Certified;
  double force_tolerance = 1e-3;
  double force_floor = 1e-6;  // k_n x0: forces below it are no load (rest.hpp)
  Relaxation relaxation = Relaxation::DashpotFire;
  FireParameters fire;  // used when relaxation is Fire or DashpotFire
};

// TrajectoryFormat: granular/trajectory_format.hpp (trajectory.hpp reads it).

struct OutputSettings {
  std::string csv = "granular.csv";  // one row per relaxed state
  std::string dump;                  // final configuration (CSV), optional
  // Trajectory frames and force networks (trajectory.hpp), written by `granular run`
  // into this folder; empty: none.
  std::string trajectory;
  TrajectoryFormat trajectory_format = TrajectoryFormat::ExtXyz;
  long long trajectory_every = 0;  // MD steps between frames; 0: a frame per recorded state
};

// How the engine runs, not what it simulates.
struct EngineSettings {
  // Threads of each step (WorldSettings::threads): results are bit-identical
  // run to run for a given count, and equal to one thread's to round-off. One by
  // default: the second core then draws (GUI) or writes frames (trajectories).
  // More than the machine's cores are capped to them, with a warning.
  int threads = 1;
};

struct Settings {
  std::string name = "scene";
  BoxSettings box;
  GrainSettings grains;
  ContactSettings contact;
  TimeStepSettings time;
  ProtocolSettings protocol;
  OutputSettings output;
  EngineSettings engine;

  // Every problem, each naming the key, the value and the fix. Empty = valid.
  std::vector<std::string> validate() const;
};

// ---------------------------------------------------------------- enum names
//
// Each enum's values listed once, in the enum's order, with the word a scene file
// uses and a label for people: to_string, the scene parser and writer, the
// messages ("allowed: ..."), `run --format`, the checkpoint's range checks and
// the GUI's choices all read these tables (the lookups: granular/enum_names.hpp;
// the tables of DampingVelocity, ContactOnset and TrajectoryFormat are beside
// them in step_scheme.hpp and trajectory_format.hpp).
inline constexpr EnumName<Boundary> kBoundaryNames[] = {
    {Boundary::RoughWalls, "walls", "rough walls"},
    {Boundary::Periodic, "periodic", "periodic"},
};
inline constexpr EnumName<CompressionMode> kCompressionModeNames[] = {
    {CompressionMode::Jump, "jump", "jump (seed)"},
    {CompressionMode::Affine, "affine", "affine"},
};
inline constexpr EnumName<StepUnit> kStepUnitNames[] = {
    {StepUnit::PackingFraction, "nu", "packing fraction"},
    {StepUnit::WallDisplacement, "displacement", "wall displacement"},
};
inline constexpr EnumName<MassRule> kMassRuleNames[] = {
    {MassRule::Area, "area", "area"},
    {MassRule::SeedLinear, "seed-linear", "seed-linear"},
};
inline constexpr EnumName<Relaxation> kRelaxationNames[] = {
    {Relaxation::Dashpot, "dashpot", "dashpot"},
    {Relaxation::Fire, "fire", "FIRE"},
    {Relaxation::DashpotFire, "dashpot-fire", "dashpot then FIRE"},
};
inline constexpr EnumName<RestCriterion> kRestCriterionNames[] = {
    {RestCriterion::Certified, "certified", "certified"},
    {RestCriterion::Kinetic, "kinetic", "kinetic"},
};
template <>
inline constexpr std::span<const EnumName<Boundary>> enum_names<Boundary>{kBoundaryNames};
template <>
inline constexpr std::span<const EnumName<CompressionMode>> enum_names<CompressionMode>{kCompressionModeNames};
template <>
inline constexpr std::span<const EnumName<StepUnit>> enum_names<StepUnit>{kStepUnitNames};
template <>
inline constexpr std::span<const EnumName<MassRule>> enum_names<MassRule>{kMassRuleNames};
template <>
inline constexpr std::span<const EnumName<Relaxation>> enum_names<Relaxation>{kRelaxationNames};
template <>
inline constexpr std::span<const EnumName<RestCriterion>> enum_names<RestCriterion>{kRestCriterionNames};

// The names as messages list them: "a" or "b"; "a", "b" or "c" (each in double quotes).
std::string quoted_name_list(const std::vector<std::string_view>& names);
template <NamedEnum E>
std::string enum_name_list() {
  std::vector<std::string_view> names;
  for (const EnumName<E>& n : enum_names<E>) names.emplace_back(n.name);
  return quoted_name_list(names);
}

}  // namespace granular
