#include "granular/scene_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/placement.hpp"
#include "granular/radii.hpp"
#include "granular/walls.hpp"

namespace granular {
namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

double free_area(const State& s) {
  return std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
}

}  // namespace

InitialScene build_scene(const Settings& settings) {
  std::vector<std::string> problems = settings.validate();
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);

  InitialScene scene;
  State& s = scene.state;
  Box& box = scene.box;
  const BoxSettings& bs = settings.box;
  const double mean_r = settings.grains.radii.mean;
  box.periodic_y = bs.boundary == Boundary::Periodic;
  box.width = bs.width;
  box.wall_radius = bs.wall_radius;

  if (!settings.grains.initial_configuration.empty()) {
    ConfigurationFile file = read_configuration(settings.grains.initial_configuration);
    s = std::move(file.state);
    if (!file.has_mass)
      for (int i = 0; i < s.size(); ++i) {
        s.mass[i] = s.kind[i] == GrainKind::Free ? grain_mass(s.radius[i], mean_r, settings.grains.mass_rule)
                                                  : bs.wall_mass;
      }
    for (int i = 0; i < s.size(); ++i) s.inv_mass[i] = s.kind[i] == GrainKind::Free ? 1.0 / s.mass[i] : 0.0;
    const int n = s.n_free;
    if (box.periodic_y) {
      if (s.size() != n) problems.push_back("grains.initial_configuration: a periodic box has no walls, but the file has wall particles (kind = bottom/top); remove them or use box.boundary = \"walls\".");
      box.height = free_area(s) / (box.width * settings.grains.placement_packing);
      for (int i = 0; i < n; ++i)
        if (s.x[i] < 0 || s.x[i] >= box.width || s.y[i] < 0 || s.y[i] >= box.height)
          problems.push_back(fmt("grains.initial_configuration: grain at (%.6g, %.6g) lies outside the periodic box [0, %.6g) x [0, %.6g) (height from grains.placement_packing); fix the file or the box.", s.x[i], s.y[i], box.width, box.height));
    } else {
      bool has_bottom = false, has_top = false;
      double yb = INFINITY, yt = -INFINITY;
      for (int i = n; i < s.size(); ++i) {
        if (s.kind[i] == GrainKind::Bottom) has_bottom = true, yb = std::min(yb, s.y[i]);
        if (s.kind[i] == GrainKind::Top) has_top = true, yt = std::max(yt, s.y[i]);
        box.wall_radius = s.radius[i];
      }
      if (has_bottom != has_top) problems.push_back("grains.initial_configuration: the file has only one wall row; give both (kind = bottom and kind = top) or neither.");
      if (!has_bottom) {
        // No walls in the file: put the rows just outside the grains.
        yb = INFINITY, yt = -INFINITY;
        for (int i = 0; i < n; ++i) yb = std::min(yb, s.y[i] - s.radius[i]), yt = std::max(yt, s.y[i] + s.radius[i]);
        box.y_bottom = yb - bs.wall_radius;
        box.y_top = yt + bs.wall_radius;
        append_wall_rows(s, box, bs.wall_spacing, bs.wall_mass);
      } else {
        box.y_bottom = yb;
        box.y_top = yt;
      }
      for (int i = 0; i < n; ++i) {
        s.x[i] -= box.width * std::floor(s.x[i] / box.width);  // periodic x: wrap into [0, W)
        if (s.y[i] <= box.y_bottom || s.y[i] >= box.y_top)
          problems.push_back(fmt("grains.initial_configuration: grain at y = %.6g is outside the walls (%.6g, %.6g); move it between them.", s.y[i], box.y_bottom, box.y_top));
      }
    }
  } else {
    const int n = settings.grains.count;
    s.resize(n);
    s.n_free = n;
    const std::vector<double> radii = draw_radii(settings.grains.radii, n);
    for (int i = 0; i < n; ++i) {
      s.radius[i] = radii[i];
      s.mass[i] = grain_mass(radii[i], mean_r, settings.grains.mass_rule);
      s.inv_mass[i] = 1.0 / s.mass[i];
    }
    const double height = free_area(s) / (box.width * settings.grains.placement_packing);
    if (box.periodic_y) {
      box.height = height;
    } else {
      box.y_bottom = 0.0;
      box.y_top = height + 2.0 * box.wall_radius;
    }
    place_grains(s, box, settings.grains.radii.seed);
    if (!box.periodic_y) append_wall_rows(s, box, bs.wall_spacing, bs.wall_mass);
  }
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);

  // Geometry: the minimum image needs every period longer than twice the largest
  // interaction range, also at the end of the sweep.
  const int n = s.n_free;
  const double r_max = s.radius.head(n).maxCoeff();
  const double range = 2.0 * r_max;
  const double area = free_area(s);
  const double nu_end = settings.protocol.nu_end;
  if (box.width <= 2.0 * range)
    problems.push_back(fmt("box.width = %.6g is too small for the largest grain (radius %.6g): the periodic width must exceed twice the largest interaction range, %.6g; widen the box.", box.width, r_max, 2.0 * range));
  if (box.periodic_y) {
    const double shrink = std::sqrt((area / (box.width * box.height)) / nu_end);
    if (box.width * shrink <= 2.0 * range || box.height * shrink <= 2.0 * range)
      problems.push_back(fmt("protocol.nu_end = %.6g: at that packing the periodic box (%.6g x %.6g) is narrower than twice the largest interaction range %.6g; use more grains or a lower nu_end.", nu_end, box.width * shrink, box.height * shrink, 2.0 * range));
  } else if (settings.protocol.step_unit == StepUnit::PackingFraction) {
    const double h_end = area / (box.width * nu_end);
    if (h_end < range)
      problems.push_back(fmt("protocol.nu_end = %.6g would bring the walls to %.6g apart, less than one largest grain (%.6g); use more grains or a lower nu_end.", nu_end, h_end, range));
  }

  // Time step from the smallest pair, never from the mean (physics.md).
  ContactLaw law{settings.contact.k_n, settings.contact.gamma_n, settings.contact.non_attractive};
  StabilityInfo& st = scene.stability;
  double m_ij_min = 0.0, m_ij_max = 0.0;
  reduced_mass_range(s, m_ij_min, m_ij_max);
  const auto smallest = collision_closed_form(law.k_n, law.gamma_n, m_ij_min);
  const auto heaviest = collision_closed_form(law.k_n, law.gamma_n, m_ij_max);
  const double t_col_smallest = collision_time(law.k_n, law.gamma_n, m_ij_min);
  const DampingVelocity damping = settings.time.damping_velocity;
  st = stability_info(m_ij_min, m_ij_max, law.k_n, law.gamma_n,
                      settings.time.dt > 0.0 ? settings.time.dt : settings.time.dt_fraction * t_col_smallest,
                      damping);
  if (const std::string why = stability_problem(st, law.gamma_n, damping); !why.empty()) problems.push_back(why);
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);

  if (st.dt > 0.1 * st.t_col_smallest)
    scene.warnings.push_back(fmt("time.dt = %.6g is more than a tenth of the smallest pair's collision time %.6g: stable, but collisions are resolved coarsely (restitution off by more than a few percent).", st.dt, st.t_col_smallest));
  if (smallest.overdamped || heaviest.overdamped) {
    const char* which = smallest.overdamped ? "every pair, the smallest included" : "the heaviest pairs";
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "contact.gamma_n = %.6g overdamps %s (the heaviest pair's critical gamma_n = "
                  "2 sqrt(k_n/m_ij) = %.6g): such contacts never separate on their own (e_n = 0) "
                  "unless contact.non_attractive = true. Allowed, but lower gamma_n for bouncing grains.",
                  law.gamma_n, which, 2.0 * std::sqrt(law.k_n / st.m_ij_max));
    scene.warnings.push_back(buf);
  }
  if (law.gamma_n == 0.0)
    scene.warnings.push_back("contact.gamma_n = 0: nothing dissipates energy, so relaxation to protocol.relaxation_threshold can only end by protocol.max_relax_steps (an error). Use gamma_n = 0 for energy-conservation checks, not for sweeps.");
  // Undamped, velocity Verlet heats a packing whose contacts open and close, at a
  // rate that grows steeply with dt (bench_stability --long, seed preset at
  // nu = 0.85 heated to E_k = 1e-3 a grain; multiples of 2 sqrt(m_ij,min/k_n)):
  // +0.5% in 10^7 steps at the presets' 0.032 x, +0.3% per 10^6 steps at 0.05 x,
  // +2% per 10^6 at 0.1 x and +32% by 8.5 10^6 steps (where the run-time guard
  // stops it), doubled within 7 10^5 steps at 0.2 x and 2 10^4 at 0.4 x (the bound).
  // Any dashpot outweighs it.
  if (law.gamma_n == 0.0 && st.dt > 0.05 * st.pair_bound)
    scene.warnings.push_back(fmt("time.dt = %.6g with contact.gamma_n = 0: stable, but velocity Verlet slowly heats a packing whose contacts open and close at this step (at 0.1 x 2 sqrt(m_ij/k_n) = %.6g a dense packing gains 2%% per 10^6 steps, faster as it heats, and the run stops as diverged once the energy has risen by a third); for long energy-conservation runs use time.dt <= %.4g (0.05 x 2 sqrt(m_ij/k_n)).", st.dt, 0.1 * st.pair_bound, 0.05 * st.pair_bound));

  scene.world.law = law;
  scene.world.dt = st.dt;
  scene.world.damping = settings.time.damping_velocity;
  scene.world.skin = 0.3 * 2.0 * mean_r;
  return scene;
}

}  // namespace granular
