// The table of scene settings (setting_specs.hpp says what reads it).
//
// Adding a setting: its field with its default in settings.hpp, and one entry
// below, where it belongs in the scene file (docs/contributing.md).
#include "setting_specs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "granular/error.hpp"
#include "granular/scene_file.hpp"
#include "granular/stability.hpp"

namespace granular::spec {

Rule positive(const char* fix) { return {.bound = Rule::Bound::Positive, .fix = fix}; }
Rule non_negative(const char* fix) { return {.bound = Rule::Bound::NonNegative, .fix = fix}; }
Rule at_least(double lo, const char* fix) { return {.bound = Rule::Bound::AtLeast, .lo = lo, .fix = fix}; }
Rule open_closed(double lo, double hi, const char* fix) {
  return {.bound = Rule::Bound::OpenClosed, .lo = lo, .hi = hi, .fix = fix};
}
Rule open_interval(double lo, double hi, const char* fix) {
  return {.bound = Rule::Bound::Open, .lo = lo, .hi = hi, .fix = fix};
}
Rule within(double lo, double hi, const char* fix) {
  return {.bound = Rule::Bound::Within, .lo = lo, .hi = hi, .fix = fix};
}
Rule no_less_than(double lo, const char* fix) { return {.bound = Rule::Bound::NoLessThan, .lo = lo, .fix = fix}; }

namespace {

// One spec from a key and its field; the type comes from the field's.
template <class Get>
SettingSpec setting(const char* key, Get, const char* unit, const char* help) {
  using T = std::remove_cvref_t<decltype(Get{}(std::declval<Settings&>()))>;
  SettingSpec k;
  k.key = key;
  k.unit = unit;
  k.help = help;
  if constexpr (std::is_same_v<T, double>) {
    k.type = Type::Float;
    k.real = [](Settings& s) -> double& { return Get{}(s); };
  } else if constexpr (std::is_same_v<T, bool>) {
    k.type = Type::Bool;
    k.flag = [](Settings& s) -> bool& { return Get{}(s); };
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    k.type = Type::Seed;
    k.seed = [](Settings& s) -> std::uint64_t& { return Get{}(s); };
  } else if constexpr (std::is_same_v<T, std::string>) {
    k.type = Type::String;
    k.text = [](Settings& s) -> std::string& { return Get{}(s); };
  } else if constexpr (std::is_enum_v<T>) {
    k.type = Type::Enum;
    for (const EnumName<T>& n : enum_names<T>) k.names.push_back(n.name);
    k.get_enum = [](const Settings& s) {
      const T v = Get{}(const_cast<Settings&>(s));  // the accessor only reads here
      for (std::size_t i = 0; i < enum_names<T>.size(); ++i)
        if (enum_names<T>[i].value == v) return static_cast<int>(i);
      return -1;
    };
    k.set_enum = [](Settings& s, int i) { Get{}(s) = enum_names<T>[static_cast<std::size_t>(i)].value; };
  } else {
    static_assert(std::is_integral_v<T> && std::is_signed_v<T>, "a setting's type the table does not know");
    k.type = Type::Int;
    k.get_int = [](const Settings& s) { return static_cast<long long>(Get{}(const_cast<Settings&>(s))); };
    k.set_int = [](Settings& s, long long v) { Get{}(s) = static_cast<T>(v); };
    k.int_min = std::numeric_limits<T>::min();
    k.int_max = std::numeric_limits<T>::max();
  }
  return k;
}

// The key is the field's path: KEY(box.width) gives "box.width" and the accessor
// of s.box.width, so the two cannot disagree.
#define KEY(path) #path, [](Settings& s) -> auto& { return s.path; }

void fixed(double lo, double hi, double& a, double& b) { a = lo, b = hi; }

bool nu_steps(const Settings& s) { return s.protocol.step_unit == StepUnit::PackingFraction; }
bool displacement_steps(const Settings& s) { return !nu_steps(s); }
bool grains_drawn(const Settings& s) { return s.grains.initial_configuration.empty(); }

// The smallest force the rest certificate may be asked to resolve, in k_n x0: the
// overlap it stands for is ~100 times a position's round-off (1e-16 of a box of
// ~10 diameters).
constexpr double kMinForceFloor = 1e-14;

const char* const kFire = "FIRE 2.0 (Guenole et al. 2020) uses {default}";

std::vector<SettingSpec> make_table() {
  std::vector<SettingSpec> t;
  auto add = [&t](SettingSpec k) { t.push_back(std::move(k)); };

  add(setting(KEY(name), "", "The scene's name, shown in pictures and reports."));

  // [box]
  add(setting(KEY(box.boundary), "",
              "Rough particle walls at the bottom and top with x periodic (walls), or periodic in both axes with "
              "isotropic affine compression (periodic)."));
  add(setting(KEY(box.width), "x0", "The box's width W; it must exceed twice the largest interaction range.")
          .rule(positive("the seed uses {default}")));
  add(setting(KEY(box.wall_spacing), "x0", "Centre distance of the wall particles.")
          .rule(positive("the default is one diameter, {default}")));
  add(setting(KEY(box.wall_radius), "x0", "Radius of the wall particles: the mean grain radius in the seed.")
          .rule(positive("the seed uses the mean radius, {default}")));
  add(setting(KEY(box.wall_mass), "m", "Mass of a wall particle: the mean grain mass in the seed.")
          .rule(positive("the seed uses the mean mass, {default}")));
  add(setting(KEY(box.bulk_margin), "x0",
              "nu_bulk is measured this far from each wall's surface; below half the packing's height.")
          .rule(non_negative("use 0 to measure nu_bulk up to the walls; the default is {default}")));
  // Read so that scene files that name it load; it never shaped the box, whose
  // height follows from the grains' area, box.width and the placement's packing.
  add(setting(KEY(box.aspect), "",
              "Unused, kept so that older scene files load: a periodic box's height is the grains' area over "
              "box.width x grains.placement_packing.")
          .rule(within(1, 1,
                       "the key shapes nothing: remove it; a periodic box's height follows from grains.count, "
                       "grains.placement_packing and box.width, so set box.width to shape the box")));

  // [grains]
  add(setting(KEY(grains.count), "",
              "N, the grains drawn (the seed gives none: 100 puts nu 0.75 to 0.90 at a height near 10).")
          .rule(within(1, kMaxGrains, "or set grains.initial_configuration to a CSV file; the default is {default}")
                    .only(grains_drawn, "unless grains.initial_configuration is set")));
  add(setting(KEY(grains.initial_configuration), "",
              "A configuration CSV instead of drawn grains, relative to the scene file; one denser than nu_start "
              "starts the sweep at the first grid point at or above it (refused past nu_end)."));
  add(setting(KEY(grains.mass_rule), "",
              "Grain masses: (R/R_mean)^2 (area), or the seed's literal R/R_mean^2 (seed-linear)."));
  add(setting(KEY(grains.placement_packing), "", "nu of the random start without overlaps.")
          .rule(open_closed(0.0, 0.6,
                            "random placement without overlap gets slow above 0.6; the default is {default}")));
  add(setting(KEY(grains.radii.mean), "x0", "Mean of the normal distribution radii are drawn from.")
          .rule(positive("the seed uses {default}")));
  add(setting(KEY(grains.radii.sd), "x0", "Standard deviation of the radii's normal distribution; 0: equal radii.")
          .rule(non_negative("use 0 for equal radii; the seed uses {default}")));
  add(setting(KEY(grains.radii.min), "x0", "Smallest radius: draws below it are drawn again.")
          .rule(positive("the seed uses {default}")));
  add(setting(KEY(grains.radii.max), "x0", "Largest radius: draws above it are drawn again.")
          .rule(positive("the seed uses {default}")));
  add(setting(KEY(grains.radii.seed), "", "Seed of the radii's and the placement's random numbers."));

  // [contact]
  // Lengths, masses and energies are in units where k_n = 1 (docs/physics.md): the
  // thresholds (relaxation_threshold, force_floor) are absolute in them, so a k_n
  // far from 1 puts rest out of reach (1e300 relaxed for ever at E_k ~ 1e277).
  add(setting(KEY(contact.k_n), "k_n", "Spring constant of the contact force k_n delta; the unit of stiffness.")
          .rule(positive("the seed uses {default}"))
          .rule(within(1e-6, 1e6,
                       "the model is dimensionless with k_n = 1, the seed's; protocol.relaxation_threshold and "
                       "protocol.force_floor are absolute in its units, so a stiffness far from 1 puts rest out of "
                       "reach")));
  add(setting(KEY(contact.gamma_n), "1/t0",
              "Dashpot strength: how much of a collision's energy each contact takes.")
          .rule(non_negative("the seed uses 1 and 1.5; 0 means no dissipation"))
          .live_as({"gamma_n (damping)", LiveKind::Log, true, [](const LiveContext& c, double& lo, double& hi) {
                      // Up to the damping the running step stays stable with (stability.hpp).
                      const double max = stability_gamma_bound(c.settings.contact.k_n, c.dt, c.stability.m_ij_min,
                                                               c.settings.time.damping_velocity);
                      lo = 1e-3, hi = std::max(1e-3, 0.999 * max);
                    }}));
  add(setting(KEY(contact.non_attractive), "",
              "Stops the dashpot pulling two separating grains together at the end of a contact.")
          .live_as({"non-attractive clamp", LiveKind::Toggle, true,
                    [](const LiveContext&, double& lo, double& hi) { fixed(0, 1, lo, hi); }}));

  // [time]
  add(setting(KEY(time.dt), "t0", "Velocity Verlet's step; below the stability bound of the smallest pair.")
          .rule(non_negative("0 chooses the step from time.dt_fraction; the default is 0"))
          .live_as({"dt (time step)", LiveKind::Log, true,
                    [](const LiveContext& c, double& lo, double& hi) {
                      const double bound = stability_bound(c.settings.contact.k_n, c.settings.contact.gamma_n,
                                                           c.stability.m_ij_min, c.settings.time.damping_velocity);
                      lo = 1e-3 * bound, hi = 0.999 * bound;
                    },
                    // 0 means: the step derived from time.dt_fraction, the one running.
                    [](const LiveContext& c) { return c.settings.time.dt == 0.0 ? c.dt : c.settings.time.dt; }}));
  add(setting(KEY(time.dt_fraction), "",
              "When time.dt is 0, the step as a fraction of the smallest pair's collision time.")
          .rule(open_closed(0.0, 0.5,
                            "a fraction of the smallest pair's collision time; the default is {default}")));
  add(setting(KEY(time.damping_velocity), "",
              "The velocity the dashpot sees: half-step (LAMMPS's), predicted or corrected (second order)."));
  add(setting(KEY(time.contact_onset), "",
              "When a contact's dashpot force begins and ends: at the step it is seen (step, LAMMPS's; e_n first "
              "order) or from the moment the overlap crosses zero (crossing; e_n second order with predicted or "
              "corrected, 20-90 % more per step)."));

  // [protocol]
  add(setting(KEY(protocol.mode), "",
              "Each step jumps the walls (the seed's: jump) or rescales every position (affine)."));
  add(setting(KEY(protocol.step_unit), "",
              "The step in packing fraction, met exactly (nu), or as a wall displacement in mean diameters."));
  add(setting(KEY(protocol.step), "nu",
              "How far each compression goes before the packing relaxes again.")
          .rule(open_interval(0.0, 0.2,
                     "with protocol.step_unit = \"nu\" the step is a packing-fraction increment; the seed uses "
                     "{default}")
                    .only(nu_steps, "with protocol.step_unit = \"nu\""))
          .rule(positive("a wall displacement in mean diameters, e.g. 0.01")
                    .only(displacement_steps, "as a wall displacement"))
          .live_as({"compression step", LiveKind::Log, false, [](const LiveContext& c, double& lo, double& hi) {
                      if (c.settings.protocol.step_unit == StepUnit::PackingFraction) fixed(1e-4, 0.05, lo, hi);
                      else fixed(1e-4, 0.5, lo, hi);
                    }}));
  add(setting(KEY(protocol.nu_start), "", "The sweep's first packing fraction; the approach to it is not recorded.")
          .rule(open_interval(0.0, 1.0, "a packing fraction; the default is {default}")));
  add(setting(KEY(protocol.nu_end), "", "The sweep ends at the last grid point at or below it.")
          .rule(open_interval(0.0, 1.0, "a packing fraction; the default is {default}")));
  add(setting(KEY(protocol.relaxation_threshold), "k_n x0^2",
              "Mean kinetic energy per grain below which a state may count as relaxed.")
          .rule(positive("mean kinetic energy per free grain; the seed uses {default}"))
          .live_as({"relaxation threshold", LiveKind::Log, false,
                    [](const LiveContext&, double& lo, double& hi) { fixed(1e-14, 1e-2, lo, hi); }}));
  add(setting(KEY(protocol.max_relax_steps), "", "The most MD steps one relaxation may take.")
          .rule(at_least(1, "the default is {default}")));
  add(setting(KEY(protocol.rest), "",
              "Rest is the kinetic threshold and force balance (certified), or the threshold alone (the seed's)."));
  add(setting(KEY(protocol.force_tolerance), "<f>",
              "Largest net force on a backbone grain, over the mean contact force, that still counts as rest.")
          .rule(open_closed(0.0, 1.0,
                            "the largest |net force| / mean contact force (and wall-pressure mismatch) a state at "
                            "rest may keep; the default is {default}; protocol.rest = \"kinetic\" drops the force "
                            "criterion (the seed's literal protocol)"))
          .live_as({"force tolerance", LiveKind::Log, false,
                    [](const LiveContext&, double& lo, double& hi) { fixed(1e-6, 1.0, lo, hi); }}));
  add(setting(KEY(protocol.force_floor), "k_n x0",
              "The smallest force scale the rest certificate resolves; smaller forces are no load.")
          .rule(open_closed(0.0, 1.0,
                            "the smallest force scale the rest certificate resolves, in k_n x0 (a contact force of "
                            "an overlap that many diameters); the default is {default}"))
          .rule(no_less_than(kMinForceFloor,
                             "a smaller force is that of an overlap below the round-off of a grain's position, which "
                             "no relaxation resolves; the default is {default}")));
  add(setting(KEY(protocol.relaxation), "",
              "How a packing comes to rest: the seed's MD (dashpot), FIRE on the springs (what it removes is "
              "booked in E_diss), or MD, then FIRE."));

  // [protocol.fire]: FIRE 2.0's values (settings.hpp; fire.hpp says what each does)
  add(setting(KEY(protocol.fire.n_min), "", "FIRE's steps downhill before its step may grow; also its first delay.")
          .rule(at_least(0, kFire)));
  add(setting(KEY(protocol.fire.f_inc), "", "FIRE's factor the step grows by.")
          .rule(open_closed(1.0, 2.0, kFire).with_note(": the factor dt grows by")));
  add(setting(KEY(protocol.fire.f_dec), "", "FIRE's factor the step is cut by after an uphill step.")
          .rule(open_interval(0.0, 1.0,
                              "the factor dt is cut by after an uphill step; FIRE 2.0 (Guenole et al. 2020) uses "
                              "{default}")));
  add(setting(KEY(protocol.fire.alpha_start), "", "FIRE's velocity mixing after a reset.")
          .rule(open_interval(0.0, 1.0,
                              "the velocity mixing after a reset; FIRE 2.0 (Guenole et al. 2020) uses {default}")));
  add(setting(KEY(protocol.fire.f_alpha), "", "FIRE's factor the mixing decays by.")
          .rule(open_closed(0.0, 1.0,
                            "the factor the mixing decays by; FIRE 2.0 (Guenole et al. 2020) uses {default}")));
  add(setting(KEY(protocol.fire.dt_max_factor), "dt",
              "FIRE's largest step, in the scene's steps; capped below the stability bound without the dashpot.")
          .rule(at_least(1.0,
                         "FIRE 2.0 (Guenole et al. 2020) uses 10; it must also keep dt_max below the stability bound")
                    .with_note(" (dt_max in units of the scene's dt)")));
  add(setting(KEY(protocol.fire.dt_min_factor), "dt", "FIRE's smallest step, in the scene's steps.")
          .rule(open_closed(0.0, 1.0, kFire).with_note(" (the smallest FIRE step, in units of the scene's dt)")));

  // [output]
  add(setting(KEY(output.csv), "", "The results CSV, one row per state at rest."));
  add(setting(KEY(output.dump), "", "The final configuration as a CSV; none when empty."));
  add(setting(KEY(output.trajectory), "",
              "A folder for `granular run`'s trajectory frames and force networks (`--trajectory`); none when "
              "empty."));
  add(setting(KEY(output.trajectory_format), "", "The frames' format: extxyz (OVITO, ASE) or vtk (ParaView)."));
  add(setting(KEY(output.trajectory_every), "", "MD steps between trajectory frames; 0: a frame per state at rest.")
          .rule(at_least(0, "the MD steps between trajectory frames; 0 writes one frame per recorded state")));

  // [engine]
  add(setting(KEY(engine.threads), "",
              "Threads of each step; more than the machine's cores are capped to them (`--threads`).")
          .rule(within(1, kMaxThreads, "the threads of each step; more than the machine's cores are capped to them")));
  return t;
}

#undef KEY

std::string replace_default(std::string fix, const std::string& value) {
  if (const auto at = fix.find("{default}"); at != std::string::npos) fix.replace(at, 9, value);
  return fix;
}

std::string bound_text(const SettingSpec& k, const Rule& r) {
  const bool integer = k.type == Type::Int;
  const auto num = [&](double v) {
    return integer ? granular::value_text(static_cast<long long>(v)) : granular::value_text(v);
  };
  using B = Rule::Bound;
  switch (r.bound) {
    case B::Positive: return "a positive finite number";
    case B::NonNegative: return "a finite number >= 0";
    case B::AtLeast: return (integer ? "an integer >= " : "a finite number >= ") + num(r.lo);
    case B::OpenClosed: return "a finite number in (" + num(r.lo) + ", " + num(r.hi) + "]";
    case B::Open: return "a finite number in (" + num(r.lo) + ", " + num(r.hi) + ")";
    case B::Within: return (integer ? "an integer in [" : "in [") + num(r.lo) + ", " + num(r.hi) + "]";
    case B::NoLessThan: return "at least " + num(r.lo);
  }
  return "";
}

bool holds(const Rule& r, double v) {
  using B = Rule::Bound;
  switch (r.bound) {
    case B::Positive: return std::isfinite(v) && v > 0.0;
    case B::NonNegative: return std::isfinite(v) && v >= 0.0;
    case B::AtLeast: return std::isfinite(v) && v >= r.lo;
    case B::OpenClosed: return std::isfinite(v) && v > r.lo && v <= r.hi;
    case B::Open: return std::isfinite(v) && v > r.lo && v < r.hi;
    case B::Within: return !(v < r.lo || v > r.hi);
    case B::NoLessThan: return !(v < r.lo);
  }
  return true;
}

// An integer against its bounds, in integers (a long long is not a double).
bool holds(const Rule& r, long long v) {
  using B = Rule::Bound;
  if (r.bound == B::AtLeast) return v >= static_cast<long long>(r.lo);
  if (r.bound == B::Within) return v >= static_cast<long long>(r.lo) && v <= static_cast<long long>(r.hi);
  return holds(r, static_cast<double>(v));
}

}  // namespace

std::string_view SettingSpec::table() const {
  const std::string_view k(key);
  const auto dot = k.rfind('.');
  return dot == std::string_view::npos ? std::string_view() : k.substr(0, dot);
}

std::string_view SettingSpec::leaf() const {
  const std::string_view k(key);
  const auto dot = k.rfind('.');
  return dot == std::string_view::npos ? k : k.substr(dot + 1);
}

double SettingSpec::number(const Settings& s) const {
  Settings& m = const_cast<Settings&>(s);  // the accessors only read here
  if (real) return real(m);
  if (flag) return flag(m) ? 1.0 : 0.0;
  if (get_int) return static_cast<double>(get_int(s));
  return NAN;
}

void SettingSpec::set_number(Settings& s, double v) const {
  if (real) real(s) = v;
  else if (flag) flag(s) = v != 0.0;
  else if (set_int) set_int(s, static_cast<long long>(v));
}

std::string SettingSpec::quote(const Settings& s) const {
  Settings& m = const_cast<Settings&>(s);  // the accessors only read here
  switch (type) {
    case Type::Float: return granular::value_text(real(m));
    case Type::Int: return granular::value_text(get_int(s));
    case Type::Seed: return std::to_string(seed(m));
    case Type::Bool: return flag(m) ? "true" : "false";
    case Type::String: return "\"" + text(m) + "\"";
    case Type::Enum: {
      const int i = get_enum(s);
      return std::string("\"") + (i < 0 ? "unknown" : names[static_cast<std::size_t>(i)]) + "\"";
    }
  }
  return "";
}

const std::vector<SettingSpec>& table() {
  static const std::vector<SettingSpec> t = make_table();
  return t;
}

const SettingSpec* find(std::string_view key) {
  for (const SettingSpec& k : table())
    if (key == k.key) return &k;
  return nullptr;
}

const std::vector<std::string>& table_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const SettingSpec& k : table()) {
      // every table a key is in, and the tables above it ("grains" for "grains.radii")
      std::string_view t = k.table();
      std::vector<std::string> chain;
      while (!t.empty()) {
        chain.emplace(chain.begin(), t);
        const auto dot = t.rfind('.');
        t = dot == std::string_view::npos ? std::string_view() : t.substr(0, dot);
      }
      for (auto& c : chain)
        if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(std::move(c));
    }
    return out;
  }();
  return names;
}

std::string own_rule_problem(const SettingSpec& k, const Settings& s) {
  if (k.type == Type::Enum) {
    if (k.get_enum(s) >= 0) return "";
    std::vector<std::string_view> names(k.names.begin(), k.names.end());
    return std::string(k.key) + " has an unknown value: must be " + quoted_name_list(names);
  }
  static const Settings defaults;  // quoted in the fixes
  for (const Rule& r : k.rules) {
    if (r.applies && !r.applies(s)) continue;
    const bool ok = k.type == Type::Int ? holds(r, k.get_int(s)) : holds(r, k.number(s));
    if (ok) continue;
    return std::string(k.key) + " = " + k.quote(s) + ": must be " + bound_text(k, r) + r.note + " (" +
           replace_default(r.fix, k.quote(defaults)) + ")";
  }
  return "";
}

std::string integer_range_text(const SettingSpec& k) {
  long long lo = k.int_min, hi = k.int_max;
  if (!k.rules.empty()) {
    const Rule& r = k.rules.front();
    lo = static_cast<long long>(r.lo);
    if (r.bound == Rule::Bound::Within) hi = static_cast<long long>(r.hi);
  }
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

std::string rules_text(const SettingSpec& k) {
  const bool integer = k.type == Type::Int;
  const auto num = [&](double v) {
    return integer ? granular::value_text(static_cast<long long>(v)) : granular::value_text(v);
  };
  switch (k.type) {
    case Type::Seed: return "[0, 18446744073709551615]";
    case Type::Bool: return "true, false";
    case Type::String: return "text without control characters";
    case Type::Enum: {
      std::string out;
      for (std::size_t i = 0; i < k.names.size(); ++i) out += fmt::format("{}\"{}\"", i ? ", " : "", k.names[i]);
      return out;
    }
    case Type::Float:
    case Type::Int: break;
  }
  std::string out;
  for (const Rule& r : k.rules) {
    using B = Rule::Bound;
    std::string b;
    switch (r.bound) {
      case B::Positive: b = "> 0"; break;
      case B::NonNegative: b = ">= 0"; break;
      case B::AtLeast: b = ">= " + num(r.lo); break;
      case B::OpenClosed: b = fmt::format("({}, {}]", num(r.lo), num(r.hi)); break;
      case B::Open: b = fmt::format("({}, {})", num(r.lo), num(r.hi)); break;
      case B::Within: b = fmt::format("[{}, {}]", num(r.lo), num(r.hi)); break;
      case B::NoLessThan: b = ">= " + num(r.lo); break;
    }
    if (*r.when) b += fmt::format(" {}", r.when);
    if (!out.empty()) out += "; ";
    out += b;
  }
  if (out.empty() && integer) out = fmt::format("[{}, {}]", k.int_min, k.int_max);
  return out;
}

}  // namespace granular::spec

namespace granular {

std::string scene_reference_markdown() {
  const auto cell = [](const std::string& text) {  // a '|' would end the cell
    std::string out;
    for (const char c : text) {
      if (c == '|') out += '\\';
      out += c;
    }
    return out;
  };
  const auto code = [&](const std::string& text) {
    return text.empty() ? std::string() : fmt::format("`{}`", cell(text));
  };
  const auto type_name = [](spec::Type t) {
    switch (t) {
      case spec::Type::Float: return "float";
      case spec::Type::Int: return "integer";
      case spec::Type::Seed: return "seed";
      case spec::Type::Bool: return "boolean";
      case spec::Type::String: return "string";
      case spec::Type::Enum: return "choice";
    }
    return "";
  };
  const Settings defaults;
  std::string out = "| key | type | default | unit | allowed | live | meaning |\n|---|---|---|---|---|---|---|\n";
  for (const spec::SettingSpec& k : spec::table())
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", code(k.key), type_name(k.type),
                       code(k.quote(defaults)), code(k.unit), cell(spec::rules_text(k)), k.is_live ? "yes" : "",
                       cell(k.help));
  return out;
}

}  // namespace granular
