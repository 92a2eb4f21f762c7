#include "granular/ensemble.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "granular/build_info.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/observables.hpp"
#include "granular/relaxation.hpp"

namespace granular {
namespace {

constexpr long long kSlice = 4096;  // steps between looks at `stop`

void check_stop(const std::atomic<bool>* stop) {
  if (stop && stop->load(std::memory_order_relaxed)) throw MemberInterrupted{};
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  double m = 0;
  for (double x : v) m += x;
  return m / static_cast<double>(v.size());
}

double sd(const std::vector<double>& v) {
  if (v.size() < 2) return NAN;
  const double m = mean(v);
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

std::vector<std::string> EnsembleOptions::validate() const {
  std::vector<std::string> p;
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 0.1))
    p.push_back(fmt::format("--tolerance {:.6g}: must be a packing-fraction width in (0, 0.1) (e.g. 1e-4)", tolerance));
  else if (std::string why = tolerance_resolution_problem(tolerance, 0.95); !why.empty())  // the finder's top
    p.push_back(why);
  if (dnu.empty()) p.push_back("the compression series above nu_J is empty: give at least two distances");
  else if (std::isfinite(tolerance) && dnu.front() < tolerance)
    p.push_back(fmt::format("the smallest distance above nu_J, {:.6g}, is below the finder's tolerance {:.6g}, "
                            "which is how well nu_J is known: start the series at the tolerance or above",
                            dnu.front(), tolerance));
  for (std::size_t k = 0; k < dnu.size(); ++k) {
    if (!(std::isfinite(dnu[k]) && dnu[k] > 0.0 && dnu[k] < 0.2))
      p.push_back(fmt::format("a distance above nu_J of {:.6g}: must be in (0, 0.2)", dnu[k]));
    else if (k > 0 && !(dnu[k] > dnu[k - 1]))
      p.push_back(fmt::format("the distances above nu_J must increase: {:.6g} follows {:.6g}", dnu[k], dnu[k - 1]));
  }
  return p;
}

Settings member_settings(const Settings& scene, const EnsembleMember& m) {
  if (!scene.grains.initial_configuration.empty())
    throw Error(ErrorKind::Scene, "an ensemble draws each member's grains from its seed, but this scene reads them "
                                  "from grains.initial_configuration = '" + scene.grains.initial_configuration +
                                  "': use a scene that places its grains (e.g. a preset)");
  if (m.grains != 0 && m.grains < kMinMemberGrains)
    throw Error(ErrorKind::Scene, fmt::format("a size of {} grains: an ensemble member needs at least {} (a jamming "
                                              "point of fewer is no packing's); give sizes of {} or more",
                                              m.grains, kMinMemberGrains, kMinMemberGrains));
  Settings s = scene;
  s.grains.radii.seed = m.seed;
  if (m.grains > 0 && m.grains != scene.grains.count) {
    s.box.width = scene.box.width * std::sqrt(static_cast<double>(m.grains) / scene.grains.count);
    s.grains.count = m.grains;
  }
  if (const auto problems = s.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  return s;
}

MemberResult run_member(const Settings& scene, const EnsembleMember& member, const EnsembleOptions& o,
                        const std::atomic<bool>* stop) {
  if (const auto problems = o.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  const auto t0 = std::chrono::steady_clock::now();
  const Settings settings = member_settings(scene, member);
  const bool periodic = settings.box.boundary == Boundary::Periodic;
  MemberResult r;
  r.member = member;
  r.grains = settings.grains.count;

  // 1. The sweep, the scene's own protocol (FIRE alone: with one inertia, as the
  //    finder's trials; experiment.hpp). It brackets the jamming point on its grid,
  //    and the finder starts from its first jammed state (its last state if none).
  const ProtocolSettings& sp = settings.protocol;
  std::unique_ptr<World> start;  // the sweep's first jammed state
  double nu_start_state = NAN, nu_below = NAN;  // its nu, and the last unjammed row's before it
  StabilityInfo stability;
  {
    ExperimentOptions eo;
    eo.uniform_inertia = sp.relaxation == Relaxation::Fire;
    Experiment e(settings, eo);
    const auto keep = [&](const Measurement& m, const World& w) {
      if (start) return;
      if (is_jammed(m, periodic, sp.force_floor)) start = std::make_unique<World>(w), nu_start_state = m.nu;
      else nu_below = m.nu;
    };
    while (!e.done()) {
      check_stop(stop);
      e.advance(kSlice, keep);
    }
    r.rows = e.rows();
    r.steps += e.world().steps();
    stability = e.stability();
    NuCOptions nopt;
    nopt.periodic = periodic;
    r.sweep = estimate_nu_c(r.rows, nopt);
    if (!start) start = std::make_unique<World>(e.world());  // never jammed: its last state, at rest
  }

  // 2. The jamming point (granular jam's search, jamming.hpp): decompressing the
  //    sweep's first jammed state ("From a sweep"); a sweep that never jams leaves
  //    its last state, from which the finder probes on up to nu_end + 0.05.
  JamOptions jo;
  jo.tolerance = o.tolerance;
  jo.from_jammed = !std::isnan(nu_start_state);
  jo.nu_low = sp.nu_start;
  jo.nu_high = std::min(0.95, sp.nu_end + 0.05);
  // The first trial down is at the sweep's last unjammed nu.
  jo.step = jo.from_jammed && !std::isnan(nu_below) ? nu_start_state - nu_below
            : sp.step_unit == StepUnit::PackingFraction ? sp.step
                                                        : 0.01;
  JammingFinder finder(settings, stability, *start, jo);
  while (!finder.advance(kSlice)) check_stop(stop);
  r.steps += finder.steps();
  r.nu_j = finder.nu_j();
  r.nu_unjammed = finder.nu_unjammed();
  const Measurement& mj = finder.at_jamming();
  r.z_c = mj.z_rattler_free;
  r.excess_at_j = mj.isostatic_excess;
  r.pressure_at_j = row_pressure(mj, periodic);

  // 3. Above nu_J: each state from the one before, relaxed by FIRE to certified
  //    rest with one inertia, like the finder's trials (jamming.hpp).
  CompressionAboveJamming above(finder.jammed_state(), r.nu_j, settings.protocol);
  const std::string who = fmt::format("ensemble: seed {}, N {}", member.seed, r.grains);
  for (double dnu : o.dnu) {
    const long long k = above.advance_to(dnu, [stop] { check_stop(stop); }, who);
    r.steps += k;
    const Measurement m = measure(above.world(), settings.box.bulk_margin, rest_tolerance(above.protocol()));
    r.above.push_back({dnu, r.nu_j + dnu, m.z_rattler_free, row_pressure(m, periodic), m.isostatic_excess, k});
  }
  const PowerSeries b = beta_series(r), p_series = psi_series(r), e_series = excess_series(r);
  r.beta = fit_power_law(b.x, b.y);
  r.psi = fit_power_law(p_series.x, p_series.y);
  r.beta_iso = fit_power_law(e_series.x, e_series.y);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.commit = build_commit();
  return r;
}

PowerSeries beta_series(const MemberResult& r) {
  PowerSeries s;
  for (const AbovePoint& a : r.above) s.x.push_back(a.dnu), s.y.push_back(a.z_rattler_free - r.z_c);
  return s;
}

PowerSeries excess_series(const MemberResult& r) {
  PowerSeries s;
  for (const AbovePoint& a : r.above) s.x.push_back(a.dnu), s.y.push_back(a.isostatic_excess);
  return s;
}

PowerSeries psi_series(const MemberResult& r) {
  PowerSeries s;
  for (const AbovePoint& a : r.above) s.x.push_back(a.dnu), s.y.push_back(a.pressure - r.pressure_at_j);
  return s;
}

EnsembleSummary summarise(const std::vector<MemberResult>& same_size, int resamples) {
  EnsembleSummary e;
  e.members = static_cast<int>(same_size.size());
  if (same_size.empty()) return e;
  e.grains = same_size.front().grains;
  std::vector<double> nu_j, nu_c, z_c;
  std::vector<PowerSeries> b, p, x;
  for (const MemberResult& r : same_size) {
    nu_j.push_back(r.nu_j);
    z_c.push_back(r.z_c);
    if (r.sweep.found) nu_c.push_back(r.sweep.nu_c);
    b.push_back(beta_series(r));
    p.push_back(psi_series(r));
    x.push_back(excess_series(r));
  }
  e.nu_j_mean = mean(nu_j), e.nu_j_sd = sd(nu_j);
  e.nu_c_mean = mean(nu_c), e.nu_c_sd = sd(nu_c);
  e.nu_c_members = static_cast<int>(nu_c.size());
  e.z_c_mean = mean(z_c), e.z_c_sd = sd(z_c);
  e.beta = fit_pooled(b, resamples, 1);
  e.psi = fit_pooled(p, resamples, 2);
  e.beta_iso = fit_pooled(x, resamples, 3);
  return e;
}

}  // namespace granular
