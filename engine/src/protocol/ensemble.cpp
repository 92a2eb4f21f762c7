#include "granular/ensemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <unistd.h>
#include <cmath>

#include "granular/build_info.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/fire.hpp"
#include "granular/mechanics.hpp"
#include "granular/observables.hpp"
#include "granular/relaxation.hpp"
#include "granular/scene_builder.hpp"

namespace granular {
namespace {

std::string member_machine() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  return cpu_model() + (host[0] ? std::string(" on ") + host : std::string());
}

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

// The mechanics of one state above nu_J, as `granular moduli --above-jam`
// measures it, but D(omega) from inertia counts (spectrum.hpp: the same bins
// as from the eigenvalues, 50 times faster at 2000 grains) and the lowest mode
// by shift-invert.
void measure_point(AbovePoint& a, const World& model, double force_floor) {
  const auto t0 = std::chrono::steady_clock::now();
  MechanicsOptions o;
  o.modes = 1;
  o.spectrum = true;
  o.count_modes = true;
  o.mode_vectors = false;
  o.participation = false;
  o.force_floor = force_floor;
  const Mechanics m = measure_mechanics(model, o);
  const ElasticModuli& e = m.moduli;
  a.backbone = e.backbone;
  a.bulk = e.bulk, a.shear_simple = e.shear_simple, a.shear_pure = e.shear_pure;
  a.wall_normal_stiffness = e.wall_normal_stiffness, a.wall_shear_stiffness = e.wall_shear_stiffness;
  a.lowest_eigenvalue = m.lowest_eigenvalue;
  a.negative_modes = m.negative_modes;
  a.omega_star = m.omega_star;
  a.modes = mode_counts(m.dos);
  a.polish_steps = m.polish_steps;
  a.mechanics_note = m.note;
  if (m.dos_method.rfind("inertia", 0) != 0)  // the fallback: say so
    a.mechanics_note += (a.mechanics_note.empty() ? "D(omega) by " : "; D(omega) by ") + m.dos_method;
  a.mechanics_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

double AbovePoint::shear(bool periodic) const {
  return periodic ? 0.5 * (shear_simple + shear_pure) : wall_shear_stiffness;
}
double AbovePoint::compression(bool periodic) const { return periodic ? bulk : wall_normal_stiffness; }

namespace {
// The centre of the lowest bin of D(omega): an omega* there or below is the
// finite packing's lowest mode, not a crossover (omega_star() gives NaN below it).
double lowest_centre(const ModeCounts& c) {
  return std::pow(10.0, (c.first_bin + 0.5) / kDosBinsPerDecade);
}
bool resolved(double omega_star, const ModeCounts& c) {
  return std::isfinite(omega_star) && !c.count.empty() && omega_star > lowest_centre(c) * (1.0 + 1e-9);
}
}  // namespace

bool AbovePoint::omega_star_resolved() const { return resolved(omega_star, modes); }

ModeCounts mode_counts(const DensityOfStates& d) {
  ModeCounts c;
  if (d.lower.empty()) return c;
  c.first_bin = static_cast<int>(std::lround(std::log10(d.lower.front()) * kDosBinsPerDecade));
  c.count = d.count;
  return c;
}

DensityOfStates pooled_density_of_states(const std::vector<const ModeCounts*>& counts) {
  DensityOfStates d;
  int lo = 0, hi = 0;
  bool any = false;
  for (const ModeCounts* c : counts) {
    if (c->count.empty()) continue;
    const int top = c->first_bin + static_cast<int>(c->count.size());
    lo = any ? std::min(lo, c->first_bin) : c->first_bin;
    hi = any ? std::max(hi, top) : top;
    any = true;
  }
  if (!any) return d;
  d.count.assign(static_cast<std::size_t>(hi - lo), 0);
  long long total = 0;
  for (const ModeCounts* c : counts)
    for (std::size_t b = 0; b < c->count.size(); ++b) {
      d.count[static_cast<std::size_t>(c->first_bin - lo) + b] += c->count[b];
      total += c->count[b];
    }
  for (int k = lo; k < hi; ++k) {
    d.lower.push_back(std::pow(10.0, static_cast<double>(k) / kDosBinsPerDecade));
    d.upper.push_back(std::pow(10.0, static_cast<double>(k + 1) / kDosBinsPerDecade));
    d.centre.push_back(std::sqrt(d.lower.back() * d.upper.back()));
    d.density.push_back(total > 0 ? static_cast<double>(d.count[static_cast<std::size_t>(k - lo)]) /
                                        (static_cast<double>(total) * (d.upper.back() - d.lower.back()))
                                  : 0.0);
  }
  return d;
}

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
                        const std::atomic<bool>* stop, const AboveObserver& measured) {
  if (const auto problems = o.validate(); !problems.empty()) throw Error(ErrorKind::Scene, problems);
  const auto t0 = std::chrono::steady_clock::now();
  const Settings settings = member_settings(scene, member);
  const bool periodic = settings.box.boundary == Boundary::Periodic;
  MemberResult r;
  r.member = member;
  r.grains = settings.grains.count;
  r.periodic = periodic;

  // 1. The sweep, the scene's own protocol (FIRE alone: with one inertia, as the
  //    finder's trials; experiment.hpp). It brackets the jamming point on its grid,
  //    and the finder starts from its first jammed state (its last state if none).
  const ProtocolSettings& sp = settings.protocol;
  std::unique_ptr<World> start;  // the sweep's first jammed state
  double nu_start_state = NAN, nu_below = NAN;  // its nu, and the last unjammed row's before it
  StabilityInfo stability;
  const bool uniform = sp.relaxation == Relaxation::Fire;
  {
    ExperimentOptions eo;
    eo.uniform_inertia = uniform;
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
  //    rest with one inertia, like the finder's trials (jamming.hpp); then its
  //    mechanics with the scene's masses (the modes'; the minimum is the same).
  //    A sweep relaxed by FIRE ran with one inertia, and so did the finder's
  //    states, so the masses (and the step that goes with them) come from the
  //    scene as built, the same grains in the same order.
  CompressionAboveJamming above(finder.jammed_state(), r.nu_j, settings.protocol);
  std::unique_ptr<World> scene_world;
  if (uniform) {
    InitialScene built = build_scene(settings);
    scene_world = std::make_unique<World>(std::move(built.state), built.box, built.world);
  }
  const World& masses = uniform ? *scene_world : finder.jammed_state();
  const std::string who = fmt::format("ensemble: seed {}, N {}", member.seed, r.grains);
  for (double dnu : o.dnu) {
    const long long k = above.advance_to(dnu, [stop] { check_stop(stop); }, who);
    r.steps += k;
    const Measurement m = measure(above.world(), settings.box.bulk_margin, rest_tolerance(above.protocol()));
    AbovePoint a;
    a.dnu = dnu, a.nu = r.nu_j + dnu, a.relax_steps = k;
    a.z_rattler_free = m.z_rattler_free, a.pressure = row_pressure(m, periodic), a.isostatic_excess = m.isostatic_excess;
    check_stop(stop);
    const World model = with_model_inertia(above.world(), masses);
    measure_point(a, model, settings.protocol.force_floor);
    r.steps += a.polish_steps;
    r.mechanics_seconds += a.mechanics_seconds;
    if (measured) measured(a, model);
    r.above.push_back(std::move(a));
  }
  const PowerSeries b = beta_series(r), p_series = psi_series(r), e_series = excess_series(r);
  r.beta = fit_power_law(b.x, b.y);
  r.psi = fit_power_law(p_series.x, p_series.y);
  r.beta_iso = fit_power_law(e_series.x, e_series.y);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.commit = build_commit();
  r.machine = member_machine();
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

namespace {
template <class F>
PowerSeries series_of(const MemberResult& r, F value) {
  PowerSeries s;
  for (const AbovePoint& a : r.above) s.x.push_back(a.dnu), s.y.push_back(value(a));
  return s;
}
}  // namespace

PowerSeries shear_series(const MemberResult& r) {
  return series_of(r, [&](const AbovePoint& a) { return a.shear(r.periodic); });
}
PowerSeries compression_series(const MemberResult& r) {
  return series_of(r, [&](const AbovePoint& a) { return a.compression(r.periodic); });
}
PowerSeries shear_ratio_series(const MemberResult& r) {
  return series_of(r, [&](const AbovePoint& a) { return a.shear(r.periodic) / a.compression(r.periodic); });
}
PowerSeries omega_star_series(const MemberResult& r) {
  return series_of(r, [](const AbovePoint& a) { return a.omega_star_resolved() ? a.omega_star : NAN; });
}

double pooled_omega_star(const std::vector<const MemberResult*>& members, std::size_t k) {
  std::vector<const ModeCounts*> counts;
  for (const MemberResult* r : members)
    if (k < r->above.size() && !r->above[k].modes.count.empty()) counts.push_back(&r->above[k].modes);
  if (counts.empty()) return NAN;
  const DensityOfStates d = pooled_density_of_states(counts);
  const double w = omega_star(d);
  return resolved(w, mode_counts(d)) ? w : NAN;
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

  // The mechanics: fits of the means (G may be < 0 in a single state).
  e.periodic = same_size.front().periodic;
  std::vector<PowerSeries> g, bulk, w;
  std::vector<double> all_bulk;
  for (const MemberResult& r : same_size) {
    g.push_back(shear_series(r));
    bulk.push_back(compression_series(r));
    w.push_back(omega_star_series(r));
    e.mechanics_seconds += r.mechanics_seconds;
    for (const AbovePoint& a : r.above) {
      ++e.states;
      e.shear_negative += a.shear(r.periodic) < 0.0;
      e.shear_simple_negative += a.shear_simple < 0.0;
      e.shear_pure_negative += a.shear_pure < 0.0;
      e.unstable += a.negative_modes > 0;
      e.floppy += a.backbone == 0;
      e.omega_star_unresolved += !a.omega_star_resolved();
      if (std::isfinite(a.compression(r.periodic))) all_bulk.push_back(a.compression(r.periodic));
    }
  }
  e.shear = fit_means(g, resamples, 4);
  e.compression = fit_means(bulk, resamples, 5);
  e.omega_star_seeds = fit_means(w, resamples, 6);
  // The pooled D(omega)'s omega*, its error over resamples of the members.
  std::vector<const MemberResult*> all;
  for (const MemberResult& r : same_size) all.push_back(&r);
  const std::vector<double> dnu = w.front().x;
  const auto pooled = [&](const std::vector<std::size_t>& pick) {
    std::vector<const MemberResult*> chosen;
    for (std::size_t k : pick) chosen.push_back(all[k]);
    std::vector<double> y;
    for (std::size_t k = 0; k < dnu.size(); ++k) y.push_back(pooled_omega_star(chosen, k));
    return fit_power_law(dnu, y);
  };
  e.omega_star = fit_bootstrapped(all.size(), pooled, resamples, 7);
  e.omega_star_pooled.x = dnu;
  for (std::size_t k = 0; k < dnu.size(); ++k) e.omega_star_pooled.y.push_back(pooled_omega_star(all, k));
  e.bulk_mean = mean(all_bulk), e.bulk_sd = sd(all_bulk);
  double lo = INFINITY, hi = -INFINITY;
  for (double v : member_means(bulk).y)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (lo > 0.0 && std::isfinite(hi)) e.bulk_ratio = hi / lo;
  return e;
}

}  // namespace granular
