// Settings::validate() and the list of an enum's names that its messages quote.
//
// Every message has the form "<dotted.key> = <value>: must be <rule> (<fix>)", so a
// user can find the line in the scene file, see what was read and what to write
// instead. Nothing here throws.
#include "granular/settings.hpp"

#include <cmath>
#include <string>

#include "granular/error.hpp"

namespace granular {

std::string quoted_name_list(const std::vector<std::string_view>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += i + 1 == names.size() ? " or " : ", ";
    out += '"';
    out += names[i];
    out += '"';
  }
  return out;
}

namespace {

class Checker {
 public:
  explicit Checker(std::vector<std::string>& out) : out_(out) {}

  // "<key> = <value>: must be <rule> (<fix>)"
  template <class T>
  void fail(const char* key, T value, const std::string& rule, const std::string& fix) {
    out_.push_back(std::string(key) + " = " + value_text(value) + ": must be " + rule + " (" + fix + ")");
  }

  // Finite and > 0. Returns whether the value passed.
  bool positive(const char* key, double v, const std::string& fix) {
    if (std::isfinite(v) && v > 0.0) return true;
    fail(key, v, "a positive finite number", fix);
    return false;
  }
  // Finite and >= 0.
  bool non_negative(const char* key, double v, const std::string& fix) {
    if (std::isfinite(v) && v >= 0.0) return true;
    fail(key, v, "a finite number >= 0", fix);
    return false;
  }
  // Finite, lo < v <= hi.
  bool in_open_closed(const char* key, double v, double lo, double hi, const std::string& fix) {
    if (std::isfinite(v) && v > lo && v <= hi) return true;
    fail(key, v, "a finite number in (" + value_text(lo) + ", " + value_text(hi) + "]", fix);
    return false;
  }
  // Finite, lo < v < hi.
  bool in_open(const char* key, double v, double lo, double hi, const std::string& fix) {
    if (std::isfinite(v) && v > lo && v < hi) return true;
    fail(key, v, "a finite number in (" + value_text(lo) + ", " + value_text(hi) + ")", fix);
    return false;
  }

  void add(std::string message) { out_.push_back(std::move(message)); }

  // A value outside its enum's table (the parser makes none; a cast can).
  template <NamedEnum E>
  void known(const char* key, E value) {
    if (!is_enum_value<E>(static_cast<long long>(value)))
      add(std::string(key) + " has an unknown value: must be " + enum_name_list<E>());
  }

 private:
  std::vector<std::string>& out_;
};

constexpr int kMaxGrains = 10'000'000;
constexpr double kMinRadiusAcceptance = 1e-3;  // of the radius draws (below)
constexpr double kMaxStates = 1e6;             // relaxed states in one sweep (below)
constexpr int kMaxThreads = 256;                // engine.threads

}  // namespace

std::vector<std::string> FireParameters::validate() const {
  std::vector<std::string> problems;
  Checker c(problems);
  const FireParameters d;  // FIRE 2.0's values, quoted in the fixes
  const std::string bitzek = "FIRE 2.0 (Guenole et al. 2020) uses ";
  if (n_min < 0)
    c.fail("protocol.fire.n_min", static_cast<long long>(n_min), "an integer >= 0",
           bitzek + value_text(static_cast<long long>(d.n_min)));
  if (!(std::isfinite(f_inc) && f_inc > 1.0 && f_inc <= 2.0))
    c.fail("protocol.fire.f_inc", f_inc, "a finite number in (1, 2]: the factor dt grows by",
           bitzek + value_text(d.f_inc));
  c.in_open("protocol.fire.f_dec", f_dec, 0.0, 1.0, "the factor dt is cut by after an uphill step; " + bitzek +
                                                          value_text(d.f_dec));
  c.in_open("protocol.fire.alpha_start", alpha_start, 0.0, 1.0,
            "the velocity mixing after a reset; " + bitzek + value_text(d.alpha_start));
  c.in_open_closed("protocol.fire.f_alpha", f_alpha, 0.0, 1.0,
                   "the factor the mixing decays by; " + bitzek + value_text(d.f_alpha));
  if (!(std::isfinite(dt_max_factor) && dt_max_factor >= 1.0))
    c.fail("protocol.fire.dt_max_factor", dt_max_factor, "a finite number >= 1 (dt_max in units of the scene's dt)",
           bitzek + "10; it must also keep dt_max below the stability bound");
  if (!(std::isfinite(dt_min_factor) && dt_min_factor > 0.0 && dt_min_factor <= 1.0))
    c.fail("protocol.fire.dt_min_factor", dt_min_factor,
           "a finite number in (0, 1] (the smallest FIRE step, in units of the scene's dt)", bitzek + value_text(d.dt_min_factor));
  return problems;
}

namespace {
// The smallest force the rest certificate may be asked to resolve, in k_n x0: the
// overlap it stands for is ~100 times a position's round-off (1e-16 of a box of
// ~10 diameters).
constexpr double kMinForceFloor = 1e-14;
}  // namespace

std::vector<std::string> Settings::validate() const {
  std::vector<std::string> problems;
  Checker c(problems);
  const Settings d;  // defaults, quoted in the fixes
  const bool walls = box.boundary == Boundary::RoughWalls;

  // [box]
  const bool width_ok = c.positive("box.width", box.width, "the seed uses " + value_text(d.box.width));
  const bool spacing_ok = c.positive("box.wall_spacing", box.wall_spacing,
                                     "the default is one diameter, " + value_text(d.box.wall_spacing));
  const bool wall_radius_ok = c.positive("box.wall_radius", box.wall_radius,
                                         "the seed uses the mean radius, " + value_text(d.box.wall_radius));
  c.positive("box.wall_mass", box.wall_mass, "the seed uses the mean mass, " + value_text(d.box.wall_mass));
  c.non_negative("box.bulk_margin", box.bulk_margin,
                 "use 0 to measure nu_bulk up to the walls; the default is " + value_text(d.box.bulk_margin));
  c.positive("box.aspect", box.aspect, "height / width of a periodic box; the default is " + value_text(d.box.aspect));
  c.known("box.boundary", box.boundary);

  // [grains]
  if (grains.initial_configuration.empty() && (grains.count < 1 || grains.count > kMaxGrains))
    c.fail("grains.count", static_cast<long long>(grains.count),
           "an integer in [1, " + value_text(static_cast<long long>(kMaxGrains)) + "]",
           "or set grains.initial_configuration to a CSV file; the default is " +
               value_text(static_cast<long long>(d.grains.count)));
  const auto& r = grains.radii;
  const bool mean_ok = c.positive("grains.radii.mean", r.mean, "the seed uses " + value_text(d.grains.radii.mean));
  c.non_negative("grains.radii.sd", r.sd, "use 0 for equal radii; the seed uses " + value_text(d.grains.radii.sd));
  const bool min_ok = c.positive("grains.radii.min", r.min, "the seed uses " + value_text(d.grains.radii.min));
  const bool max_ok = c.positive("grains.radii.max", r.max, "the seed uses " + value_text(d.grains.radii.max));
  if (mean_ok && min_ok && max_ok) {
    if (r.min > r.mean)
      c.fail("grains.radii.min", r.min, "<= grains.radii.mean = " + value_text(r.mean),
             "lower grains.radii.min or raise grains.radii.mean");
    if (r.max < r.mean)
      c.fail("grains.radii.max", r.max, ">= grains.radii.mean = " + value_text(r.mean),
             "raise grains.radii.max or lower grains.radii.mean");
    // Radii are normal draws redrawn outside [min, max] (radii.cpp): each grain takes
    // 1 / p draws on average, p the normal's mass inside the range. A range of no
    // width, or an sd that dwarfs it, would redraw for ever.
    if (r.sd > 0.0 && std::isfinite(r.sd) && r.min <= r.mean && r.mean <= r.max) {
      const auto phi = [&](double x) { return 0.5 * std::erfc(-(x - r.mean) / (r.sd * std::sqrt(2.0))); };
      const double kept = phi(r.max) - phi(r.min);
      if (!(kept >= kMinRadiusAcceptance))
        c.add("grains.radii.sd = " + value_text(r.sd) + " with [grains.radii.min, grains.radii.max] = [" +
              value_text(r.min) + ", " + value_text(r.max) + "]: only a fraction " + value_text(kept) +
              " of the normal draws falls in the range (at least " + value_text(kMinRadiusAcceptance) +
              " is needed, or drawing the radii would not end): set grains.radii.sd = 0 for equal radii, lower "
              "grains.radii.sd or widen [grains.radii.min, grains.radii.max]");
    }
  }
  c.in_open_closed("grains.placement_packing", grains.placement_packing, 0.0, 0.6,
                   "random placement without overlap gets slow above 0.6; the default is " +
                       value_text(d.grains.placement_packing));
  c.known("grains.mass_rule", grains.mass_rule);

  // [contact]
  // Lengths, masses and energies are in units where k_n = 1 (physics.md): the
  // thresholds (relaxation_threshold, force_floor) are absolute in them, so a k_n
  // far from 1 puts rest out of reach (1e300 relaxed for ever at E_k ~ 1e277).
  if (c.positive("contact.k_n", contact.k_n, "the seed uses " + value_text(d.contact.k_n)) &&
      (contact.k_n < 1e-6 || contact.k_n > 1e6))
    c.fail("contact.k_n", contact.k_n, "in [1e-06, 1e+06]",
           "the model is dimensionless with k_n = 1, the seed's; protocol.relaxation_threshold and "
           "protocol.force_floor are absolute in its units, so a stiffness far from 1 puts rest out of reach");
  c.non_negative("contact.gamma_n", contact.gamma_n, "the seed uses 1 and 1.5; 0 means no dissipation");

  // [time]
  c.non_negative("time.dt", time.dt, "0 chooses the step from time.dt_fraction; the default is 0");
  c.in_open_closed("time.dt_fraction", time.dt_fraction, 0.0, 0.5,
                   "a fraction of the smallest pair's collision time; the default is " +
                       value_text(d.time.dt_fraction));
  c.known("time.damping_velocity", time.damping_velocity);

  // [protocol]
  const bool nu_unit = protocol.step_unit == StepUnit::PackingFraction;
  if (nu_unit) {
    c.in_open("protocol.step", protocol.step, 0.0, 0.2,
              "with protocol.step_unit = \"nu\" the step is a packing-fraction increment; the seed uses " +
                  value_text(d.protocol.step));
  } else {
    c.positive("protocol.step", protocol.step, "a wall displacement in mean diameters, e.g. 0.01");
  }
  const bool start_ok = c.in_open("protocol.nu_start", protocol.nu_start, 0.0, 1.0,
                                  "a packing fraction; the default is " + value_text(d.protocol.nu_start));
  const bool end_ok = c.in_open("protocol.nu_end", protocol.nu_end, 0.0, 1.0,
                                "a packing fraction; the default is " + value_text(d.protocol.nu_end));
  if (start_ok && end_ok && protocol.nu_start > protocol.nu_end)
    c.fail("protocol.nu_start", protocol.nu_start, "<= protocol.nu_end = " + value_text(protocol.nu_end),
           "swap them: the protocol compresses from nu_start up to nu_end");
  // Each state is a whole relaxation: a sweep of millions of them would not end.
  if (nu_unit && start_ok && end_ok && protocol.step > 0.0 && protocol.nu_start <= protocol.nu_end) {
    const double states = std::floor((protocol.nu_end - protocol.nu_start) / protocol.step) + 1.0;
    if (states > kMaxStates)
      c.fail("protocol.step", protocol.step,
             "large enough for at most " + value_text(kMaxStates) + " states from protocol.nu_start to nu_end (this "
             "step makes " + value_text(states) + ", each a full relaxation)",
             "use protocol.step >= " + value_text((protocol.nu_end - protocol.nu_start) / (kMaxStates - 1.0)) +
                 " or narrow [protocol.nu_start, protocol.nu_end]");
  }
  // The grains' expected area, count pi <r^2>, when they are drawn (NaN with a
  // configuration file, or when the radii are unusable): the checks below estimate
  // the packing's height from it, H = A / (W nu).
  const double grain_area = std::acos(-1.0) * (r.mean * r.mean + r.sd * r.sd);
  const bool area_known = grains.initial_configuration.empty() && grains.count >= 1 && std::isfinite(box.width) &&
                          box.width > 0.0 && r.mean > 0.0 && std::isfinite(r.sd) && start_ok && end_ok &&
                          protocol.nu_start <= protocol.nu_end;
  const double area = area_known ? grains.count * grain_area : NAN;
  // The height at its densest, nu_end: less than one grain is a box the grains
  // cannot fill (too few grains, or a box far too wide); a bulk_margin that eats
  // it leaves no band to measure nu_bulk in (observables.cpp), a nu_bulk of NaN in
  // every row.
  if (walls && area_known && std::isfinite(box.bulk_margin) && std::isfinite(r.max)) {
    const double height = area / (box.width * protocol.nu_end);
    const double diameter = 2.0 * r.max;
    if (height < diameter) {  // fewer grains than one layer: the real cause, named once
      const double count_needed = std::ceil(diameter * box.width * protocol.nu_end / grain_area);
      const double width_fits = area / (diameter * protocol.nu_end);
      std::string fix;
      if (count_needed <= kMaxGrains)
        fix = "raise grains.count to at least " + value_text(static_cast<long long>(count_needed));
      if (width_fits > 2.0 * diameter)  // the narrowest box the minimum image allows (below)
        fix += (fix.empty() ? "narrow" : " or narrow") + std::string(" box.width to at most ") + value_text(width_fits);
      if (fix.empty()) fix = "use more grains in a narrower box";
      c.add("grains.count = " + value_text(static_cast<long long>(grains.count)) + " in box.width = " +
            value_text(box.width) + ": at protocol.nu_end = " + value_text(protocol.nu_end) +
            " the packing would be about " + value_text(height) + " tall, less than one largest grain (2 * "
            "grains.radii.max = " + value_text(diameter) + "): " + fix);
    } else if (2.0 * box.bulk_margin >= height)
      c.fail("box.bulk_margin", box.bulk_margin,
             "below half the packing's height at protocol.nu_end (about " + value_text(height) +
                 "), or no bulk is left between the margins to measure nu_bulk in",
             "use box.bulk_margin < " + value_text(0.5 * height) + "; the default is " +
                 value_text(d.box.bulk_margin));
  }
  // In wall displacements the count of states is estimated from the same area:
  // the gap closes by A/W (1/nu_start - 1/nu_end), step mean diameters at a time.
  if (!nu_unit && area_known && protocol.step > 0.0 && std::isfinite(protocol.step)) {
    const double closing = area / box.width * (1.0 / protocol.nu_start - 1.0 / protocol.nu_end);
    const double states = closing / (protocol.step * 2.0 * r.mean);
    if (states > kMaxStates)
      c.fail("protocol.step", protocol.step,
             "large enough for at most " + value_text(kMaxStates) + " states from protocol.nu_start to nu_end (this "
             "step makes about " + value_text(states) + ", each a full relaxation)",
             "use protocol.step >= " + value_text(protocol.step * states / kMaxStates) +
                 " or narrow [protocol.nu_start, protocol.nu_end]");
  }
  c.positive("protocol.relaxation_threshold", protocol.relaxation_threshold,
             "mean kinetic energy per free grain; the seed uses " + value_text(d.protocol.relaxation_threshold));
  if (protocol.max_relax_steps < 1)
    c.fail("protocol.max_relax_steps", protocol.max_relax_steps, "an integer >= 1",
           "the default is " + value_text(d.protocol.max_relax_steps));
  c.known("protocol.mode", protocol.mode);
  c.known("protocol.step_unit", protocol.step_unit);
  c.known("protocol.relaxation", protocol.relaxation);
  c.known("protocol.rest", protocol.rest);
  if (engine.threads < 1 || engine.threads > kMaxThreads)
    c.fail("engine.threads", static_cast<long long>(engine.threads), "an integer in [1, " + std::to_string(kMaxThreads) + "]",
           "the threads of each step; more than the machine's cores are capped to them");
  if (output.trajectory_every < 0)
    c.fail("output.trajectory_every", output.trajectory_every, "an integer >= 0",
           "the MD steps between trajectory frames; 0 writes one frame per recorded state");
  c.known("output.trajectory_format", output.trajectory_format);
  c.in_open_closed("protocol.force_tolerance", protocol.force_tolerance, 0.0, 1.0,
                   "the largest |net force| / mean contact force (and wall-pressure mismatch) a state at rest "
                   "may keep; the default is " + value_text(d.protocol.force_tolerance) +
                       "; protocol.rest = \"kinetic\" drops the force criterion (the seed's literal protocol)");
  if (c.in_open_closed("protocol.force_floor", protocol.force_floor, 0.0, 1.0,
                       "the smallest force scale the rest certificate resolves, in k_n x0 (a contact force of an "
                       "overlap that many diameters); the default is " + value_text(d.protocol.force_floor)) &&
      protocol.force_floor < kMinForceFloor)
    c.fail("protocol.force_floor", protocol.force_floor, "at least " + value_text(kMinForceFloor),
           "a smaller force is that of an overlap below the round-off of a grain's position, which no relaxation "
           "resolves; the default is " + value_text(d.protocol.force_floor));
  for (auto& p : protocol.fire.validate()) c.add(std::move(p));
  if (box.boundary == Boundary::Periodic && !nu_unit)
    c.add(std::string("protocol.step_unit = \"") + to_string(protocol.step_unit) +
          "\": a periodic box (box.boundary = \"periodic\") has no wall to displace, so it is "
          "compressed in steps of nu (set protocol.step_unit = \"nu\" or box.boundary = \"walls\")");

  // Geometry (physics.md, Boundaries): with the minimum-image convention the box must be
  // wider than twice the largest interaction range. Between grains the range is 2 R_max;
  // between a grain and a wall particle it is R_max + wall_radius (walls do not interact
  // with each other).
  if (width_ok && max_ok) {
    double range = 2.0 * r.max;
    std::string range_text = "2 * grains.radii.max = " + value_text(range);
    if (walls && wall_radius_ok && r.max + box.wall_radius > range) {
      range = r.max + box.wall_radius;
      range_text = "grains.radii.max + box.wall_radius = " + value_text(range);
    }
    const double needed = 2.0 * range;
    if (!(box.width > needed))
      c.fail("box.width", box.width,
             "wider than twice the largest interaction range, 2 * (" + range_text + ") = " + value_text(needed),
             "set box.width above " + value_text(needed) + " or lower grains.radii.max");
  }
  if (walls && width_ok && spacing_ok && box.width < box.wall_spacing)
    c.fail("box.width", box.width, ">= box.wall_spacing = " + value_text(box.wall_spacing) + " for rough walls",
           "set box.width to at least " + value_text(box.wall_spacing) + " or lower box.wall_spacing");
  // A row far denser than its particles touches a grain with so many of them at
  // once that the contact stiffness outruns the time step (the seed diverged at
  // 1e-3; at 1e-300 the particle count overflowed), and it is smooth long before.
  if (walls && spacing_ok && wall_radius_ok && box.wall_spacing < 0.1 * box.wall_radius)
    c.fail("box.wall_spacing", box.wall_spacing,
           ">= box.wall_radius / 10 = " + value_text(0.1 * box.wall_radius) +
               ": a grain on a denser row touches so many wall particles at once that no time step keeps it stable",
           "the default is one diameter, " + value_text(d.box.wall_spacing));
  // A grain narrower than the gap between two wall particles falls through the wall.
  if (walls && spacing_ok && wall_radius_ok && min_ok) {
    const double gap = box.wall_spacing - 2.0 * box.wall_radius;
    if (gap >= 2.0 * r.min)
      c.fail("box.wall_spacing", box.wall_spacing,
             "below 2 * (box.wall_radius + grains.radii.min) = " + value_text(2.0 * (box.wall_radius + r.min)) +
                 ", or the smallest grains fall through the gaps in the wall",
             "the default is one diameter, " + value_text(d.box.wall_spacing));
  }

  return problems;
}

}  // namespace granular
