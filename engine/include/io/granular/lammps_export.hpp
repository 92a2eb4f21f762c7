// A scene or a running state written out for LAMMPS (`granular export-lammps`):
// a data file, an input script that runs the same model and the same compression
// protocol, and what is needed to read LAMMPS's dumps back (tests, benchmark).
//
// Design note. The model is LAMMPS pair_style gran/hooke with Kt = 0, gamma_t = 0,
// xmu = 0, dampflag 0 (docs/physics.md, The contact force): F = [k_n delta - m_eff gamma_n
// v_n] n with m_eff = m_i m_j / (m_i + m_j) and the same gamma_n as ours (not
// halved), as long as no fix freeze exists, so the walls are simply left out of
// fix nve. In LAMMPS 29Sep2021 (Debian 12's package) gran/hooke does not clamp
// the force by default; its `limit_damping` keyword does, which is our
// contact.non_attractive = true (older LAMMPS sources clamp unconditionally;
// a LAMMPS without the keyword refuses a clamped export rather than running
// another model). pair_style granular (hooke, damping mass_velocity) is the same
// law and can be asked for instead (LammpsPairStyle::Granular).
// A data file's density becomes mass through 4/3 pi r^3 density even in 2D. The
// density is chosen, ulp by ulp, so that LAMMPS's own arithmetic gives back our
// mass bit for bit; for the ~10% of radii where no double does, the exact mass
// goes into mass.granular (an atomfile) that the script `set`s.
// LAMMPS's fix nve gives the dashpot the half-step velocity: the engine's
// DampingVelocity::HalfStep. Then the two step the same equations in the same
// order and differ only by round-off (summation order, the periodic image
// arithmetic), which tests/lammps measures.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "granular/settings.hpp"
#include "granular/state.hpp"
#include "granular/world.hpp"

namespace granular {

// Both give the same law; each gets `limit_damping` when contact.non_attractive.
enum class LammpsPairStyle {
  GranHooke,  // pair_style gran/hooke k_n 0 gamma_n 0 0 0 (docs/physics.md's law)
  Granular,   // pair_style granular, hooke k_n gamma_n, damping mass_velocity, no tangential force
};

struct LammpsExportOptions {
  LammpsPairStyle pair = LammpsPairStyle::GranHooke;
  // 0: the scene's compression protocol (relax, record, compress, to nu_end).
  // > 0: a plain `run` of this many steps from the state, no protocol moves.
  long long run_steps = 0;
  // > 0: dump id type x y vx vy (%.17g, sorted by id) to dump.granular every so
  // many steps (step 0 included).
  long long dump_every = 0;
  long long thermo_every = 1000;
  std::string command_line;  // quoted in the script's header; optional
};

struct LammpsExport {
  std::string data;    // data.granular
  std::string input;   // in.granular
  std::string masses;  // mass.granular (LAMMPS atomfile); empty when every density is exact
  std::string pair_style;    // "gran/hooke" or "granular"
  bool clamped = false;      // limit_damping (contact.non_attractive)
  int atoms = 0;
  int exact_density_atoms = 0;  // atoms whose density alone gives the exact mass
  std::vector<std::string> warnings;  // where LAMMPS will not run what the engine runs
};

// The scene as build_scene makes it (grains placed, walls added, dt chosen).
// Throws Error(Scene) / Error(Input) as build_scene does.
LammpsExport export_lammps(const Settings& settings, const LammpsExportOptions& options = {});

// A given state (for instance a running world's): positions, velocities and masses
// as they are; box and world settings (dt, law) as given.
LammpsExport export_lammps(const Settings& settings, const State& state, const Box& box,
                           const WorldSettings& world, const LammpsExportOptions& options = {});

// Writes DIR/data.granular, DIR/in.granular and (when needed) DIR/mass.granular;
// creates DIR. Throws Error(Output) naming the path and the fix.
void write_lammps_export(const std::string& dir, const LammpsExport& e);

// LAMMPS's arithmetic for a data-file line of atom_style sphere: radius = 0.5 *
// diameter, mass = density * (4.0 * MY_PI / 3.0 * r * r * r).
double lammps_sphere_mass(double diameter, double density);
// A density that makes lammps_sphere_mass(2 radius, density) == mass exactly, or
// nothing when no double does.
std::optional<double> lammps_exact_density(double radius, double mass);

// One frame of a LAMMPS dump with columns id type x y vx vy (any order; more are
// ignored), rows in file order.
struct LammpsDumpFrame {
  long long step = 0;
  double box_lo[2] = {0, 0}, box_hi[2] = {0, 0};
  std::vector<long long> id;
  std::vector<int> type;
  std::vector<double> x, y, vx, vy;
};
// Throws Error(Input) naming the file and line.
std::vector<LammpsDumpFrame> read_lammps_dump(const std::string& path);

// From a LAMMPS log (log.lammps or its screen output): the loop times of each
// `run` ("Loop time of T on P procs for S steps with N atoms").
struct LammpsLoopTime {
  double seconds = 0;
  int procs = 0;
  long long steps = 0, atoms = 0;
};
std::vector<LammpsLoopTime> read_lammps_loop_times(const std::string& log_text);

}  // namespace granular
