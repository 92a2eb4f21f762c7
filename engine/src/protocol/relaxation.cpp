#include "granular/relaxation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granular/error.hpp"
#include "granular/rattlers.hpp"

namespace granular {
namespace {

constexpr long long kFirstInterval = 16;
constexpr long long kLongestInterval = 512;
// The longest dashpot phase of "dashpot-fire", in slowest collision times.
constexpr long long kDashpotPhaseLimit = 200;

}  // namespace

Relaxer::Relaxer(const ProtocolSettings& protocol, const StabilityInfo& stability, const WorldSettings& world)
    : stability_(stability) {
  const double dt = world.dt;
  min_steps_ = std::max<long long>(1, std::llround(std::ceil(stability_.t_col_heaviest / dt)));
  if (protocol.relaxation == Relaxation::Dashpot) return;
  fire_ = std::make_unique<FireRelaxation>(protocol.fire, dt);
  // FIRE runs on the springs alone (fire.hpp), so its step is bounded by the
  // scene's stability bound at gamma_n = 0 (stability.hpp). dt_max is derived
  // (dt_max_factor dt), so a dt near the damped bound, or a large factor, is capped
  // with a word rather than refused; the cap also holds after a live change of dt.
  const double bound = stability_bound(world.law.k_n, 0.0, stability_.m_ij_min);
  fire_dt_cap_ = 0.999 * bound;
  if (!(fire_->dt_max() < bound)) {
    warning_ = fmt::format(
        "protocol.fire.dt_max_factor = {0:.6g}: FIRE's largest step, {0:.6g} x dt = {1:.6g}, would pass the "
        "stability bound without the dashpot, {2:.6g}, of the smallest pair; FIRE caps it at {3:.6g} ({4:.3g} dt). "
        "Set dt_max_factor below {5:.6g}, or a smaller time.dt, to silence this.",
        protocol.fire.dt_max_factor, fire_->dt_max(), bound, fire_dt_cap_, fire_dt_cap_ / dt, bound / dt);
  }
}

void Relaxer::restart(const World& w, const ProtocolSettings& protocol) {
  progress_ = Progress{};  // nothing carries over: a relaxation depends only on the state it starts from
  checks_ = 0;
  certificate_ = RestCertificate{};
  if (fire_) fire_->restart(w.settings().dt, fire_dt_cap_);
  if (protocol.relaxation == Relaxation::Fire) progress_.phase = RelaxPhase::Fire;
}

void Relaxer::start_fire(World& w) {
  progress_.phase = RelaxPhase::Fire;
  progress_.interval = kFirstInterval;
  fire_->restart(w.settings().dt, fire_dt_cap_);
}

bool Relaxer::step(World& w, const ProtocolSettings& protocol, long long steps) {
  const bool fire = progress_.phase == RelaxPhase::Fire;
  if (fire) fire_->step(w);  // FIRE's dt, the dashpot suspended
  else w.step();
  if (relaxed(w, protocol, steps)) return true;
  if (progress_.phase == RelaxPhase::Fire && fire) fire_->update(w);  // Bitzek's F1 - F4 after the check
  return false;
}

bool Relaxer::kinetic_met(const World& w, const ProtocolSettings& protocol, long long steps) const {
  if (!(w.mean_kinetic_energy() <= protocol.relaxation_threshold)) return false;
  const bool md = progress_.phase == RelaxPhase::Dashpot;
  if (protocol.rest == RestCriterion::Kinetic) {
    if (steps < min_steps_) return false;
    // A reset zeroes every velocity: wait as after a wall jump (design note).
    return md || fire_->time_since_reset() >= stability_.t_col_heaviest;
  }
  return !md || steps >= min_steps_;
}

bool Relaxer::relaxed(World& w, const ProtocolSettings& protocol, long long steps) {
  const bool dashpot_fire = progress_.phase == RelaxPhase::Dashpot && protocol.relaxation == Relaxation::DashpotFire;
  if (dashpot_fire && steps >= kDashpotPhaseLimit * min_steps_) {
    // The dashpots did not bring the kinetic energy down in that long: a grain
    // that touches nothing keeps its speed for ever. FIRE stops it.
    start_fire(w);
    return false;
  }
  if (!kinetic_met(w, protocol, steps)) return false;
  const bool handoff = dashpot_fire;
  if (protocol.rest == RestCriterion::Kinetic) {
    if (!handoff) return true;
    start_fire(w);
    return false;
  }
  if (handoff) {
    // The dashpots brought it down to the threshold: at rest already, or FIRE finishes.
    if (check(w, protocol, steps)) return true;
    start_fire(w);
    return false;
  }
  const double proxy = max_force2(w);
  const double limit = protocol.force_tolerance * progress_.force_scale;
  if (!(proxy <= limit * limit) && steps < progress_.next_check) return false;
  return check(w, protocol, steps);
}

bool Relaxer::check(const World& w, const ProtocolSettings& protocol, long long steps) {
  certificate_ = certify(w, protocol);
  ++checks_;
  progress_.force_scale = certificate_.force_scale;
  if (certificate_.at_rest) return true;
  progress_.next_check = steps + progress_.interval;
  progress_.interval = std::min(2 * progress_.interval, kLongestInterval);
  return false;
}

RestCertificate Relaxer::certify(const World& w, const ProtocolSettings& protocol) {
  const std::vector<Contact> contacts = w.contacts();
  const Rattlers rattlers = find_rattlers(w.state(), contacts);
  return certify_rest(w.state(), w.box(), contacts, rattlers, w.settings().law.k_n, w.mean_kinetic_energy(),
                      rest_tolerance(protocol));
}

Relaxer::Progress Relaxer::progress() const {
  Progress p = progress_;
  if (fire_) p.fire = fire_->progress();
  return p;
}

void Relaxer::restore(const Progress& p) {
  progress_ = p;
  if (fire_) fire_->restore(p.fire);
}

std::string Relaxer::residual(const World& w, const ProtocolSettings& protocol) const {
  return describe_residual(certify(w, protocol),
                           rest_tolerance(protocol));
}

ProtocolSettings fire_to_force_balance(double force_tolerance, long long max_steps) {
  ProtocolSettings p;
  p.relaxation = Relaxation::Fire;
  p.rest = RestCriterion::Certified;
  p.force_tolerance = force_tolerance;
  p.relaxation_threshold = 1e-16;
  p.max_relax_steps = max_steps;
  return p;
}

long long relax_until_rest(World& w, Relaxer& r, const ProtocolSettings& protocol, const std::string& what) {
  r.restart(w, protocol);
  for (long long k = 1;; ++k) {
    if (r.step(w, protocol, k)) return k;
    if (k >= protocol.max_relax_steps)
      throw Error(ErrorKind::Relaxation,
                  fmt::format("{}: protocol.max_relax_steps = {} reached without reaching rest: {}. Raise "
                              "max_relax_steps or loosen protocol.force_tolerance.",
                              what, protocol.max_relax_steps, r.residual(w, protocol)));
  }
}

}  // namespace granular
