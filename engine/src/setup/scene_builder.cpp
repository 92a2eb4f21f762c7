#include "granular/scene_builder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <fstream>
#include <string>
#include <thread>

#include <sys/resource.h>

#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "placement.hpp"
#include "radii.hpp"
#include "walls.hpp"

namespace granular {

std::uint64_t available_memory() {
  std::uint64_t bytes = std::numeric_limits<std::uint64_t>::max();
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    std::uint64_t kib = 0;
    if (key == "MemAvailable:" && meminfo >> kib) {
      bytes = kib * 1024;
      break;
    }
    meminfo.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  rlimit limit{};
  if (::getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY)
    bytes = std::min<std::uint64_t>(bytes, limit.rlim_cur);
  return bytes;
}

std::string memory_problem(long long grains, std::uint64_t available) {
  const double need = static_cast<double>(grains) * kPeakBytesPerGrain;
  if (need <= static_cast<double>(available)) return "";
  const double gib = 1024.0 * 1024.0 * 1024.0;
  return fmt::format("grains.count = {}: needs about {:.2f} GiB ({} bytes a grain at its peak, while the packing "
                     "is built), and this machine has {:.2f} GiB available: lower grains.count to at most {}",
                     grains, need / gib, kPeakBytesPerGrain, static_cast<double>(available) / gib,
                     static_cast<long long>(static_cast<double>(available) / kPeakBytesPerGrain));
}

namespace {

using Problems = std::vector<std::string>;

void throw_if(const Problems& problems) {
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
}

double free_area(const State& s) {
  return std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
}

// The height at which the grains fill grains.placement_packing of the box.
double placement_height(const State& s, const Settings& settings) {
  return free_area(s) / (settings.box.width * settings.grains.placement_packing);
}

// --- grains drawn and placed (the default) ------------------------------------

void draw_and_place(const Settings& settings, State& s, Box& box) {
  const int n = settings.grains.count;
  s.resize(n);
  s.n_free = n;
  const std::vector<double> radii = draw_radii(settings.grains.radii, n);
  for (int i = 0; i < n; ++i) {
    s.radius[i] = radii[i];
    s.mass[i] = grain_mass(radii[i], settings.grains.radii.mean, settings.grains.mass_rule);
    s.inv_mass[i] = 1.0 / s.mass[i];
  }
  const double height = placement_height(s, settings);
  if (box.periodic_y) {
    box.height = height;
  } else {
    box.y_bottom = 0.0;
    box.y_top = height + 2.0 * box.wall_radius;
  }
  place_grains(s, box, settings.grains.radii.seed);
  if (!box.periodic_y) append_wall_rows(s, box, settings.box.wall_spacing, settings.box.wall_mass);
}

// --- grains read from grains.initial_configuration ----------------------------

void fill_masses(const Settings& settings, bool file_has_mass, State& s) {
  if (!file_has_mass)
    for (int i = 0; i < s.size(); ++i)
      s.mass[i] = s.kind[i] == GrainKind::Free
                      ? grain_mass(s.radius[i], settings.grains.radii.mean, settings.grains.mass_rule)
                      : settings.box.wall_mass;
  for (int i = 0; i < s.size(); ++i) s.inv_mass[i] = s.kind[i] == GrainKind::Free ? 1.0 / s.mass[i] : 0.0;
}

void fit_periodic_box(const Settings& settings, const State& s, Box& box, Problems& problems) {
  if (s.size() != s.n_free)
    problems.push_back("grains.initial_configuration: a periodic box has no walls, but the file has wall particles (kind = bottom/top); remove them or use box.boundary = \"walls\".");
  box.height = placement_height(s, settings);
  for (int i = 0; i < s.n_free; ++i)
    if (s.x[i] < 0 || s.x[i] >= box.width || s.y[i] < 0 || s.y[i] >= box.height)
      problems.push_back(fmt::format("grains.initial_configuration: grain at ({:.6g}, {:.6g}) lies outside the periodic box [0, {:.6g}) x [0, {:.6g}) (height from grains.placement_packing); fix the file or the box.", s.x[i], s.y[i], box.width, box.height));
}

// The file's wall rows, or (when it has none) rows just outside its grains.
void fit_walls(const Settings& settings, State& s, Box& box, Problems& problems) {
  const int n = s.n_free;
  bool has_bottom = false, has_top = false;
  double yb = INFINITY, yt = -INFINITY;
  for (int i = n; i < s.size(); ++i) {
    if (s.kind[i] == GrainKind::Bottom) has_bottom = true, yb = std::min(yb, s.y[i]);
    if (s.kind[i] == GrainKind::Top) has_top = true, yt = std::max(yt, s.y[i]);
    box.wall_radius = s.radius[i];
  }
  if (has_bottom != has_top)
    problems.push_back("grains.initial_configuration: the file has only one wall row; give both (kind = bottom and kind = top) or neither.");
  if (!has_bottom) {
    yb = INFINITY, yt = -INFINITY;
    for (int i = 0; i < n; ++i) yb = std::min(yb, s.y[i] - s.radius[i]), yt = std::max(yt, s.y[i] + s.radius[i]);
    box.y_bottom = yb - settings.box.wall_radius;
    box.y_top = yt + settings.box.wall_radius;
    append_wall_rows(s, box, settings.box.wall_spacing, settings.box.wall_mass);
  } else {
    box.y_bottom = yb;
    box.y_top = yt;
  }
  for (int i = 0; i < n; ++i) {
    s.x[i] -= box.width * std::floor(s.x[i] / box.width);  // periodic x: wrap into [0, W)
    if (s.y[i] <= box.y_bottom || s.y[i] >= box.y_top)
      problems.push_back(fmt::format("grains.initial_configuration: grain at y = {:.6g} is outside the walls ({:.6g}, {:.6g}); move it between them.", s.y[i], box.y_bottom, box.y_top));
  }
}

// Grains a file piles on each other: a pair whose centres are closer than half
// the sum of their radii (an overlap of over half of it), or a cell of the
// grid holding more centres than disks of half the smallest radius could fill
// without that. A packing relaxes from overlaps of a few percent; from these
// the springs' forces would blow it apart in the first steps (a divergence
// blaming the time step), and a pile of N at one point makes the neighbour
// list N^2. Counting per cell first keeps the check O(N) on such a pile.
void check_piles(const State& s, const Box& box, Problems& problems) {
  const int n = s.n_free;
  if (n < 2) return;
  const double r_max = s.radius.head(n).maxCoeff(), r_min = s.radius.head(n).minCoeff();
  const double cell = 2.0 * r_max;
  const double x0 = s.x.head(n).minCoeff(), y0 = s.y.head(n).minCoeff();
  const long long nx = std::max(1LL, static_cast<long long>((s.x.head(n).maxCoeff() - x0) / cell) + 1);
  const long long ny = std::max(1LL, static_cast<long long>((s.y.head(n).maxCoeff() - y0) / cell) + 1);
  std::vector<std::pair<long long, int>> in_cell(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const long long cx = std::min(nx - 1, static_cast<long long>((s.x[i] - x0) / cell));
    const long long cy = std::min(ny - 1, static_cast<long long>((s.y[i] - y0) / cell));
    in_cell[static_cast<std::size_t>(i)] = {cy * nx + cx, i};
  }
  std::sort(in_cell.begin(), in_cell.end());
  const double most = (cell + r_min) * (cell + r_min) / (std::acos(-1.0) * 0.25 * r_min * r_min);
  for (std::size_t a = 0; a < in_cell.size();) {
    std::size_t b = a;
    while (b < in_cell.size() && in_cell[b].first == in_cell[a].first) ++b;
    if (static_cast<double>(b - a) > most) {
      const int g = in_cell[a].second;
      problems.push_back(fmt::format("grains.initial_configuration: {} grains have their centres within {:.3g} of "
                                     "({:.6g}, {:.6g}): they pile on each other (overlaps of more than half their "
                                     "radii); spread them out, or let the program place the grains (leave "
                                     "grains.initial_configuration out)",
                                     b - a, cell, s.x[g], s.y[g]));
      return;
    }
    for (std::size_t p = a; p < b; ++p)
      for (std::size_t q = p + 1; q < b; ++q) {
        const int i = in_cell[p].second, j = in_cell[q].second;
        double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
        dx -= box.width * std::round(dx / box.width);
        if (box.periodic_y) dy -= box.height * std::round(dy / box.height);
        if (dx * dx + dy * dy < 0.25 * (s.radius[i] + s.radius[j]) * (s.radius[i] + s.radius[j])) {
          problems.push_back(fmt::format("grains.initial_configuration: grains {} and {} (rows of the file's free "
                                         "grains) at ({:.6g}, {:.6g}) and ({:.6g}, {:.6g}) overlap by more than half "
                                         "the sum of their radii; move them apart (a packing relaxes from overlaps of "
                                         "a few percent)",
                                         i + 1, j + 1, s.x[i], s.y[i], s.x[j], s.y[j]));
          return;
        }
      }
    a = b;
  }
}

void read_grains(const Settings& settings, State& s, Box& box, Problems& problems) {
  ConfigurationFile file;
  try {
    file = read_configuration(settings.grains.initial_configuration);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::Input) throw;
    throw Error(ErrorKind::Input, "grains.initial_configuration = '" + settings.grains.initial_configuration +
                                      "': " + e.what());
  }
  s = std::move(file.state);
  fill_masses(settings, file.has_mass, s);
  if (box.periodic_y) fit_periodic_box(settings, s, box, problems);
  else fit_walls(settings, s, box, problems);
  check_piles(s, box, problems);
}

// --- checks and the time step ---------------------------------------------------

// The minimum image needs every period longer than twice the largest interaction
// range, also at the end of the sweep.
void check_geometry(const Settings& settings, const State& s, const Box& box, Problems& problems) {
  const double r_max = s.radius.head(s.n_free).maxCoeff();
  const double range = 2.0 * r_max;
  const double area = free_area(s);
  const double nu_end = settings.protocol.nu_end;
  if (box.width <= 2.0 * range)
    problems.push_back(fmt::format("box.width = {:.6g} is too small for the largest grain (radius {:.6g}): the periodic width must exceed twice the largest interaction range, {:.6g}; widen the box.", box.width, r_max, 2.0 * range));
  if (box.periodic_y) {
    const double shrink = std::sqrt((area / (box.width * box.height)) / nu_end);
    if (box.width * shrink <= 2.0 * range || box.height * shrink <= 2.0 * range)
      problems.push_back(fmt::format("protocol.nu_end = {:.6g}: at that packing the periodic box ({:.6g} x {:.6g}) is narrower than twice the largest interaction range {:.6g}; use more grains or a lower nu_end.", nu_end, box.width * shrink, box.height * shrink, 2.0 * range));
  } else if (settings.protocol.step_unit == StepUnit::PackingFraction) {
    const double h_end = area / (box.width * nu_end);
    if (h_end < range)
      problems.push_back(fmt::format("protocol.nu_end = {:.6g} would bring the walls to {:.6g} apart, less than one largest grain ({:.6g}); use more grains or a lower nu_end.", nu_end, h_end, range));
  }
}

// A relaxation lasts at least one collision time of the heaviest pair
// (Experiment's min_relax): a step so small that this outlasts
// protocol.max_relax_steps leaves no state that could come to rest (time.dt,
// time.dt_fraction or box.wall_mass at 1e-300 ended in exit 6). Named by the key
// that made the step small.
std::string time_step_too_small(const Settings& settings, const State& s, double m_ij_max, double dt,
                                double t_col_smallest) {
  const double t_col_heaviest = collision_time(settings.contact.k_n, settings.contact.gamma_n, m_ij_max);
  const double steps = t_col_heaviest / dt;
  const auto max_steps = static_cast<double>(settings.protocol.max_relax_steps);
  if (!(steps > max_steps)) return "";
  const std::string why = fmt::format(
      "one collision of the heaviest pair (t_col = {:.6g}) takes {:.3g} steps of dt = {:.6g}, more than "
      "protocol.max_relax_steps = {} allows a whole relaxation, so no state could come to rest",
      t_col_heaviest, steps, dt, settings.protocol.max_relax_steps);
  if (settings.time.dt > 0.0)
    return fmt::format("time.dt = {:.6g}: {}; use time.dt >= {:.4g} (or 0: time.dt_fraction of the smallest pair's "
                       "collision time)",
                       settings.time.dt, why, t_col_heaviest / max_steps);
  double lightest_grain = std::numeric_limits<double>::infinity();
  for (int i = 0; i < s.n_free; ++i) lightest_grain = std::min(lightest_grain, s.mass[i]);
  if (s.size() > s.n_free && settings.box.wall_mass < 1e-3 * lightest_grain)
    return fmt::format("box.wall_mass = {:.6g} sets the smallest pair's collision time ({:.3g}) and with it dt: {}; "
                       "use a wall mass near the grains' (the seed uses the mean mass, 1)",
                       settings.box.wall_mass, t_col_smallest, why);
  return fmt::format("time.dt_fraction = {:.6g}: {}; use time.dt_fraction >= {:.3g} (the default is 0.02)",
                     settings.time.dt_fraction, why, settings.time.dt_fraction * steps / max_steps);
}

// The time step from the smallest pair, never from the mean (docs/physics.md).
StabilityInfo choose_time_step(const Settings& settings, const State& s, Problems& problems) {
  const ContactSettings& c = settings.contact;
  double m_ij_min = 0.0, m_ij_max = 0.0;
  reduced_mass_range(s, m_ij_min, m_ij_max);
  const double t_col_smallest = collision_time(c.k_n, c.gamma_n, m_ij_min);
  const double dt = settings.time.dt > 0.0 ? settings.time.dt : settings.time.dt_fraction * t_col_smallest;
  StabilityInfo st = stability_info(m_ij_min, m_ij_max, c.k_n, c.gamma_n, dt, settings.time.damping_velocity);
  if (const std::string why = stability_problem(st, c.gamma_n, settings.time.damping_velocity); !why.empty())
    problems.push_back(why);
  else if (const std::string slow = time_step_too_small(settings, s, m_ij_max, dt, t_col_smallest); !slow.empty())
    problems.push_back(slow);
  return st;
}

// Speeds from a configuration file: a grain that moves more than half the
// neighbour list's skin in one step passes through others unseen (the list is
// rebuilt after skin/2 of travel), whatever the stability bound says, so the
// speed, not dt, is named.
void check_initial_speeds(const Settings& settings, const State& s, double dt, double skin, Problems& problems) {
  int fastest = -1;
  double v_max = 0.0;
  for (int i = 0; i < s.n_free; ++i) {
    const double v = std::hypot(s.vx[i], s.vy[i]);
    if (!(v <= v_max)) v_max = v, fastest = i;
  }
  if (fastest >= 0 && !(v_max * dt <= 0.5 * skin))
    problems.push_back(fmt::format(
        "{}: free grain {} (counting the file's free rows from 0) starts with speed {:.6g}: it would move {:.6g} per time step (dt = {:.6g}), more "
        "than half the neighbour list's skin, {:.6g}, so no step could see its collisions. Give speeds below {:.4g} "
        "(or leave vx and vy out: grains then start at rest)",
        settings.grains.initial_configuration, fastest, v_max, v_max * dt, dt, 0.5 * skin,
        0.5 * skin / dt));
}

// Allowed, but worth saying.
std::vector<std::string> warnings_for(const Settings& settings, const StabilityInfo& st) {
  std::vector<std::string> out;
  const double k_n = settings.contact.k_n, gamma_n = settings.contact.gamma_n;
  if (st.dt > 0.1 * st.t_col_smallest)
    out.push_back(fmt::format("time.dt = {:.6g} is more than a tenth of the smallest pair's collision time {:.6g}: stable, but collisions are resolved coarsely (restitution off by more than a few percent).", st.dt, st.t_col_smallest));
  const bool smallest_overdamped = collision_closed_form(k_n, gamma_n, st.m_ij_min).overdamped;
  if (smallest_overdamped || collision_closed_form(k_n, gamma_n, st.m_ij_max).overdamped)
    out.push_back(fmt::format(
        "contact.gamma_n = {:.6g} overdamps {} (the heaviest pair's critical gamma_n = 2 sqrt(k_n/m_ij) = {:.6g}): "
        "such contacts never separate on their own (e_n = 0) unless contact.non_attractive = true. Allowed, but "
        "lower gamma_n for bouncing grains.",
        gamma_n, smallest_overdamped ? "every pair, the smallest included" : "the heaviest pairs",
        2.0 * std::sqrt(k_n / st.m_ij_max)));
  if (gamma_n == 0.0)
    out.push_back("contact.gamma_n = 0: nothing dissipates energy, so relaxation to protocol.relaxation_threshold can only end by protocol.max_relax_steps (an error). Use gamma_n = 0 for energy-conservation checks, not for sweeps.");
  // Undamped, velocity Verlet heats a packing whose contacts open and close, at a
  // rate that grows steeply with dt (README, Stability: the long runs); any
  // dashpot outweighs it.
  if (gamma_n == 0.0 && st.dt > 0.05 * st.pair_bound)
    out.push_back(fmt::format("time.dt = {:.6g} with contact.gamma_n = 0: stable, but velocity Verlet slowly heats a packing whose contacts open and close at this step, faster as it heats, and the run stops as diverged once the energy has risen by a third (README, Stability: long runs); for long energy-conservation runs use time.dt <= {:.4g} (0.05 x 2 sqrt(m_ij/k_n)).", st.dt, 0.05 * st.pair_bound));
  return out;
}

}  // namespace

InitialScene build_scene(const Settings& settings) {
  throw_if(settings.validate());
  InitialScene scene;
  Box& box = scene.box;
  box.periodic_y = settings.box.boundary == Boundary::Periodic;
  box.width = settings.box.width;
  box.wall_radius = settings.box.wall_radius;

  Problems problems;
  if (settings.grains.initial_configuration.empty()) {
    if (std::string why = memory_problem(settings.grains.count, available_memory()); !why.empty())
      throw Error(ErrorKind::Scene, why);
    draw_and_place(settings, scene.state, box);
  }
  else read_grains(settings, scene.state, box, problems);
  throw_if(problems);

  check_geometry(settings, scene.state, box, problems);
  scene.stability = choose_time_step(settings, scene.state, problems);
  const double skin = 0.3 * 2.0 * settings.grains.radii.mean;  // 0.3 mean diameters
  if (!settings.grains.initial_configuration.empty() && problems.empty())
    check_initial_speeds(settings, scene.state, scene.stability.dt, skin, problems);
  throw_if(problems);
  scene.warnings = warnings_for(settings, scene.stability);

  scene.world.law = ContactLaw{settings.contact.k_n, settings.contact.gamma_n, settings.contact.non_attractive};
  scene.world.dt = scene.stability.dt;
  scene.world.damping = settings.time.damping_velocity;
  scene.world.contact_onset = settings.time.contact_onset;
  scene.world.skin = skin;
  scene.world.threads = settings.engine.threads;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (scene.world.threads > cores) {
    scene.warnings.push_back(fmt::format("engine.threads = {} is more than this machine's {} cores: using {}",
                                         scene.world.threads, cores, cores));
    scene.world.threads = cores;
  }
  return scene;
}

}  // namespace granular
