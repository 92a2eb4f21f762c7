// Settings::validate(): each key's own rules from its spec (setting_specs.cpp),
// and the rules across keys, each a named function below.
//
// Every message has the form "<dotted.key> = <value>: must be <rule> (<fix>)", so a
// user can find the line in the scene file, see what was read and what to write
// instead. Nothing here throws.
#include "granular/settings.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "granular/error.hpp"
#include "setting_specs.hpp"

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

constexpr double kMinRadiusAcceptance = 1e-3;  // of the radius draws (radii_draws_end)
constexpr double kMaxStates = 1e6;             // relaxed states in one sweep (sweep_length_*)

// Collects the problems: each key's own rules from its spec, in the order asked
// for, and the messages of the rules across keys.
class Checker {
 public:
  Checker(const Settings& s, std::vector<std::string>& out) : s_(s), out_(out), done_(spec::table().size()) {}

  // The own rules of `which` (a key, a table ending in '.', or "" for every key)
  // that have not run yet, in the table's order.
  void own_rules(std::string_view which) {
    const auto& keys = spec::table();
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::string_view key = keys[i].key;
      const bool match = which.empty() || key == which || (which.back() == '.' && key.starts_with(which));
      if (!match || done_[i]) continue;
      done_[i] = true;
      if (std::string p = spec::own_rule_problem(keys[i], s_); !p.empty()) {
        failed_.push_back(key);
        out_.push_back(std::move(p));
      }
    }
  }
  // Whether the key's own rules ran and held: the rules across keys read only
  // values that are usable on their own.
  bool ok(std::string_view key) const {
    const auto& keys = spec::table();
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (key == keys[i].key) return done_[i] && std::find(failed_.begin(), failed_.end(), key) == failed_.end();
    return false;
  }

  // "<key> = <value>: must be <rule> (<fix>)"
  template <class T>
  void fail(const char* key, T value, const std::string& rule, const std::string& fix) {
    out_.push_back(std::string(key) + " = " + value_text(value) + ": must be " + rule + " (" + fix + ")");
  }
  void add(std::string message) { out_.push_back(std::move(message)); }

 private:
  const Settings& s_;
  std::vector<std::string>& out_;
  std::vector<bool> done_;
  std::vector<std::string_view> failed_;
};

// ---------------------------------------------------------------- rules across keys

// grains.radii.min <= mean <= max.
void radii_around_their_mean(Checker& c, const Settings& s) {
  const RadiusDistribution& r = s.grains.radii;
  if (!(c.ok("grains.radii.mean") && c.ok("grains.radii.min") && c.ok("grains.radii.max"))) return;
  if (r.min > r.mean)
    c.fail("grains.radii.min", r.min, "<= grains.radii.mean = " + value_text(r.mean),
           "lower grains.radii.min or raise grains.radii.mean");
  if (r.max < r.mean)
    c.fail("grains.radii.max", r.max, ">= grains.radii.mean = " + value_text(r.mean),
           "raise grains.radii.max or lower grains.radii.mean");
}

// Radii are normal draws redrawn outside [min, max] (radii.cpp): each grain takes
// 1 / p draws on average, p the normal's mass inside the range. A range of no
// width, or an sd that dwarfs it, would redraw for ever.
void radii_draws_end(Checker& c, const Settings& s) {
  const RadiusDistribution& r = s.grains.radii;
  if (!(c.ok("grains.radii.mean") && c.ok("grains.radii.min") && c.ok("grains.radii.max"))) return;
  if (!(r.sd > 0.0 && std::isfinite(r.sd) && r.min <= r.mean && r.mean <= r.max)) return;
  const auto phi = [&](double x) { return 0.5 * std::erfc(-(x - r.mean) / (r.sd * std::sqrt(2.0))); };
  const double kept = phi(r.max) - phi(r.min);
  if (!(kept >= kMinRadiusAcceptance))
    c.add("grains.radii.sd = " + value_text(r.sd) + " with [grains.radii.min, grains.radii.max] = [" +
          value_text(r.min) + ", " + value_text(r.max) + "]: only a fraction " + value_text(kept) +
          " of the normal draws falls in the range (at least " + value_text(kMinRadiusAcceptance) +
          " is needed, or drawing the radii would not end): set grains.radii.sd = 0 for equal radii, lower "
          "grains.radii.sd or widen [grains.radii.min, grains.radii.max]");
}

bool sweep_bounds_ok(const Checker& c) { return c.ok("protocol.nu_start") && c.ok("protocol.nu_end"); }

// The protocol compresses from nu_start up to nu_end.
void sweep_goes_up(Checker& c, const Settings& s) {
  const ProtocolSettings& p = s.protocol;
  if (sweep_bounds_ok(c) && p.nu_start > p.nu_end)
    c.fail("protocol.nu_start", p.nu_start, "<= protocol.nu_end = " + value_text(p.nu_end),
           "swap them: the protocol compresses from nu_start up to nu_end");
}

// Each state is a whole relaxation: a sweep of millions of them would not end.
void sweep_length_in_nu(Checker& c, const Settings& s) {
  const ProtocolSettings& p = s.protocol;
  if (!(p.step_unit == StepUnit::PackingFraction && sweep_bounds_ok(c) && p.step > 0.0 && p.nu_start <= p.nu_end))
    return;
  const double states = std::floor((p.nu_end - p.nu_start) / p.step) + 1.0;
  if (states > kMaxStates)
    c.fail("protocol.step", p.step,
           "large enough for at most " + value_text(kMaxStates) + " states from protocol.nu_start to nu_end (this "
           "step makes " + value_text(states) + ", each a full relaxation)",
           "use protocol.step >= " + value_text((p.nu_end - p.nu_start) / (kMaxStates - 1.0)) +
               " or narrow [protocol.nu_start, protocol.nu_end]");
}

double mean_grain_area(const RadiusDistribution& r) { return std::acos(-1.0) * (r.mean * r.mean + r.sd * r.sd); }

// The grains' expected area, count pi <r^2>, when they are drawn (none with a
// configuration file, or when the radii or the sweep are unusable): the rules
// below estimate the packing's height from it, H = A / (W nu).
std::optional<double> expected_grains_area(const Checker& c, const Settings& s) {
  const RadiusDistribution& r = s.grains.radii;
  if (s.grains.initial_configuration.empty() && s.grains.count >= 1 && std::isfinite(s.box.width) &&
      s.box.width > 0.0 && r.mean > 0.0 && std::isfinite(r.sd) && sweep_bounds_ok(c) &&
      s.protocol.nu_start <= s.protocol.nu_end)
    return s.grains.count * mean_grain_area(r);
  return std::nullopt;
}

// The height at its densest, nu_end: less than one grain is a box the grains
// cannot fill (too few grains, or a box far too wide); a bulk_margin that eats
// it leaves no band to measure nu_bulk in (observables.cpp), a nu_bulk of NaN in
// every row.
void packing_height(Checker& c, const Settings& s) {
  const RadiusDistribution& r = s.grains.radii;
  const std::optional<double> area = expected_grains_area(c, s);
  if (!(s.box.boundary == Boundary::RoughWalls && area && std::isfinite(s.box.bulk_margin) && std::isfinite(r.max)))
    return;
  const double nu_end = s.protocol.nu_end, width = s.box.width;
  const double height = *area / (width * nu_end);
  const double diameter = 2.0 * r.max;
  if (height < diameter) {  // fewer grains than one layer: the real cause, named once
    const double count_needed = std::ceil(diameter * width * nu_end / mean_grain_area(r));
    const double width_fits = *area / (diameter * nu_end);
    std::string fix;
    if (count_needed <= kMaxGrains)
      fix = "raise grains.count to at least " + value_text(static_cast<long long>(count_needed));
    if (width_fits > 2.0 * diameter)  // the narrowest box the minimum image allows (box_wider_than_its_range)
      fix += (fix.empty() ? "narrow" : " or narrow") + std::string(" box.width to at most ") + value_text(width_fits);
    if (fix.empty()) fix = "use more grains in a narrower box";
    c.add("grains.count = " + value_text(static_cast<long long>(s.grains.count)) + " in box.width = " +
          value_text(width) + ": at protocol.nu_end = " + value_text(nu_end) +
          " the packing would be about " + value_text(height) + " tall, less than one largest grain (2 * "
          "grains.radii.max = " + value_text(diameter) + "): " + fix);
  } else if (2.0 * s.box.bulk_margin >= height) {
    c.fail("box.bulk_margin", s.box.bulk_margin,
           "below half the packing's height at protocol.nu_end (about " + value_text(height) +
               "), or no bulk is left between the margins to measure nu_bulk in",
           "use box.bulk_margin < " + value_text(0.5 * height) + "; the default is " +
               value_text(Settings{}.box.bulk_margin));
  }
}

// In wall displacements the count of states is estimated from the same area:
// the gap closes by A/W (1/nu_start - 1/nu_end), step mean diameters at a time.
void sweep_length_in_displacement(Checker& c, const Settings& s) {
  const ProtocolSettings& p = s.protocol;
  const std::optional<double> area = expected_grains_area(c, s);
  if (!(p.step_unit != StepUnit::PackingFraction && area && p.step > 0.0 && std::isfinite(p.step))) return;
  const double closing = *area / s.box.width * (1.0 / p.nu_start - 1.0 / p.nu_end);
  const double states = closing / (p.step * 2.0 * s.grains.radii.mean);
  if (states > kMaxStates)
    c.fail("protocol.step", p.step,
           "large enough for at most " + value_text(kMaxStates) + " states from protocol.nu_start to nu_end (this "
           "step makes about " + value_text(states) + ", each a full relaxation)",
           "use protocol.step >= " + value_text(p.step * states / kMaxStates) +
               " or narrow [protocol.nu_start, protocol.nu_end]");
}

void periodic_box_steps_in_nu(Checker& c, const Settings& s) {
  if (s.box.boundary == Boundary::Periodic && s.protocol.step_unit != StepUnit::PackingFraction)
    c.add(std::string("protocol.step_unit = \"") + to_string(s.protocol.step_unit) +
          "\": a periodic box (box.boundary = \"periodic\") has no wall to displace, so it is "
          "compressed in steps of nu (set protocol.step_unit = \"nu\" or box.boundary = \"walls\")");
}

// The wall keys mean nothing in a periodic box: a value other than the default
// there was meant for walls, and would be ignored without a word.
void wall_keys_unused_in_a_periodic_box(Checker& c, const Settings& s) {
  if (s.box.boundary != Boundary::Periodic) return;
  const Settings d;
  const std::pair<const char*, double BoxSettings::*> keys[] = {{"box.wall_spacing", &BoxSettings::wall_spacing},
                                                        {"box.wall_radius", &BoxSettings::wall_radius},
                                                        {"box.wall_mass", &BoxSettings::wall_mass},
                                                        {"box.bulk_margin", &BoxSettings::bulk_margin}};
  for (const auto& [key, field] : keys)
    if (c.ok(key) && s.box.*field != d.box.*field)
      c.add(std::string(key) + " = " + value_text(s.box.*field) +
            ": a periodic box (box.boundary = \"periodic\") has no walls, so this key would change nothing "
            "(remove it, keep its default " + value_text(d.box.*field) + ", or set box.boundary = \"walls\")");
}

// Geometry (docs/physics.md, Boundaries): with the minimum-image convention the box must be
// wider than twice the largest interaction range. Between grains the range is 2 R_max;
// between a grain and a wall particle it is R_max + wall_radius (walls do not interact
// with each other).
void box_wider_than_its_range(Checker& c, const Settings& s) {
  if (!(c.ok("box.width") && c.ok("grains.radii.max"))) return;
  const double r_max = s.grains.radii.max;
  double range = 2.0 * r_max;
  std::string range_text = "2 * grains.radii.max = " + value_text(range);
  if (s.box.boundary == Boundary::RoughWalls && c.ok("box.wall_radius") && r_max + s.box.wall_radius > range) {
    range = r_max + s.box.wall_radius;
    range_text = "grains.radii.max + box.wall_radius = " + value_text(range);
  }
  const double needed = 2.0 * range;
  if (!(s.box.width > needed))
    c.fail("box.width", s.box.width,
           "wider than twice the largest interaction range, 2 * (" + range_text + ") = " + value_text(needed),
           "set box.width above " + value_text(needed) + " or lower grains.radii.max");
}

bool walls_usable(const Checker& c, const Settings& s) {
  return s.box.boundary == Boundary::RoughWalls && c.ok("box.wall_spacing") && c.ok("box.wall_radius");
}

void box_holds_a_wall_row(Checker& c, const Settings& s) {
  if (s.box.boundary == Boundary::RoughWalls && c.ok("box.width") && c.ok("box.wall_spacing") &&
      s.box.width < s.box.wall_spacing)
    c.fail("box.width", s.box.width, ">= box.wall_spacing = " + value_text(s.box.wall_spacing) + " for rough walls",
           "set box.width to at least " + value_text(s.box.wall_spacing) + " or lower box.wall_spacing");
}

// A row far denser than its particles touches a grain with so many of them at
// once that the contact stiffness outruns the time step (the seed diverged at
// 1e-3; at 1e-300 the particle count overflowed), and it is smooth long before.
void wall_row_not_too_dense(Checker& c, const Settings& s) {
  if (walls_usable(c, s) && s.box.wall_spacing < 0.1 * s.box.wall_radius)
    c.fail("box.wall_spacing", s.box.wall_spacing,
           ">= box.wall_radius / 10 = " + value_text(0.1 * s.box.wall_radius) +
               ": a grain on a denser row touches so many wall particles at once that no time step keeps it stable",
           "the default is one diameter, " + value_text(Settings{}.box.wall_spacing));
}

// A grain narrower than the gap between two wall particles falls through the wall.
void wall_gaps_hold_the_grains(Checker& c, const Settings& s) {
  if (!(walls_usable(c, s) && c.ok("grains.radii.min"))) return;
  const double gap = s.box.wall_spacing - 2.0 * s.box.wall_radius;
  if (gap >= 2.0 * s.grains.radii.min)
    c.fail("box.wall_spacing", s.box.wall_spacing,
           "below 2 * (box.wall_radius + grains.radii.min) = " +
               value_text(2.0 * (s.box.wall_radius + s.grains.radii.min)) +
               ", or the smallest grains fall through the gaps in the wall",
           "the default is one diameter, " + value_text(Settings{}.box.wall_spacing));
}

}  // namespace

std::vector<std::string> FireParameters::validate() const {
  std::vector<std::string> problems;
  Settings s;
  s.protocol.fire = *this;
  Checker c(s, problems);
  c.own_rules("protocol.fire.");
  return problems;
}

std::vector<std::string> Settings::validate() const {
  std::vector<std::string> problems;
  Checker c(*this, problems);
  // Each key's own rules come from its spec (setting_specs.cpp). The calls name
  // keys only to keep the order the messages have always come in, so a scene with
  // several problems lists them as it did; the last call checks whatever key is
  // not named (a new one).
  c.own_rules("box.");
  c.own_rules("grains.count");
  c.own_rules("grains.radii.");
  radii_around_their_mean(c, *this);
  radii_draws_end(c, *this);
  c.own_rules("grains.");
  c.own_rules("contact.");
  c.own_rules("time.");
  c.own_rules("protocol.step");
  c.own_rules("protocol.nu_start");
  c.own_rules("protocol.nu_end");
  sweep_goes_up(c, *this);
  sweep_length_in_nu(c, *this);
  packing_height(c, *this);
  sweep_length_in_displacement(c, *this);
  c.own_rules("protocol.relaxation_threshold");
  c.own_rules("protocol.max_relax_steps");
  c.own_rules("engine.");
  c.own_rules("output.");
  c.own_rules("protocol.");
  periodic_box_steps_in_nu(c, *this);
  wall_keys_unused_in_a_periodic_box(c, *this);
  box_wider_than_its_range(c, *this);
  box_holds_a_wall_row(c, *this);
  wall_row_not_too_dense(c, *this);
  wall_gaps_hold_the_grains(c, *this);
  c.own_rules("");
  return problems;
}

}  // namespace granular
