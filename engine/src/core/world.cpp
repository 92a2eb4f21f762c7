#include "granular/world.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "granular/error.hpp"
#include "granular/stability.hpp"
#include "contact_onset.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"
#include "vector_path.hpp"
#include "walls.hpp"

namespace granular {
namespace {

class PhaseTimer {
 public:
  explicit PhaseTimer(double& slot) : slot_(slot), t0_(std::chrono::steady_clock::now()) {}
  ~PhaseTimer() {
    slot_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& slot_;
  std::chrono::steady_clock::time_point t0_;
};

// One grain range of the first half step; returns the largest squared move since
// the list's build. Specialised and free of branches, so the compiler vectorises
// it (with __restrict on the parameters): the wrap at the seam (one period back if
// past an edge) and the minimum image (minimum_image, as selects) are exact. The
// max and the check for a grain still outside are vector passes after the loop (a
// max is exact in any order); a grain that has moved more than a period in one
// step (only a diverging run does) is put back by a floor.
template <bool Predicted, bool PeriodicY, bool Tracked>
[[gnu::always_inline]] inline double first_half(double* __restrict x, double* __restrict y, double* __restrict vx, double* __restrict vy,
                  double* __restrict pvx, double* __restrict pvy, double* __restrict drift,
                  const double* __restrict fx, const double* __restrict fy, const double* __restrict inv_m,
                  const double* __restrict x0, const double* __restrict y0, const double W, const double H,
                  const double dt, const double h, const int begin, const int end) {
  const double half_w = 0.5 * W, half_h = 0.5 * H;
  for (int i = begin; i < end; ++i) {
    if constexpr (Predicted) {
      pvx[i] = vx[i] + dt * fx[i] * inv_m[i];
      pvy[i] = vy[i] + dt * fy[i] * inv_m[i];
    }
    const double ux = vx[i] + h * fx[i] * inv_m[i];
    const double uy = vy[i] + h * fy[i] * inv_m[i];
    vx[i] = ux;
    vy[i] = uy;
    double xn = x[i] + dt * ux;
    xn = xn >= W ? xn - W : xn;
    xn = xn < 0.0 ? xn + W : xn;
    double yn = y[i] + dt * uy;
    if constexpr (PeriodicY) {
      yn = yn >= H ? yn - H : yn;
      yn = yn < 0.0 ? yn + H : yn;
    }
    x[i] = xn;
    y[i] = yn;
    if constexpr (Tracked) {
      double dx = xn - x0[i];
      dx = dx > half_w ? dx - W : (dx < -half_w ? dx + W : dx);
      double dy = yn - y0[i];
      if constexpr (PeriodicY) dy = dy > half_h ? dy - H : (dy < -half_h ? dy + H : dy);
      drift[i] = dx * dx + dy * dy;
    }
  }
  const int count = end - begin;
  if (count <= 0) return 0.0;
  // Vector reductions: any() of a comparison is a scalar loop with an exit test,
  // which cost a fifth of this function. PropagateNumbers skips a NaN, as the
  // comparisons did (the divergence guard is what answers a NaN).
  const auto xs = Eigen::Map<const Eigen::ArrayXd>(x + begin, count);
  bool outside = xs.minCoeff<Eigen::PropagateNumbers>() < 0.0 || xs.maxCoeff<Eigen::PropagateNumbers>() >= W;
  if constexpr (PeriodicY) {
    const auto ys = Eigen::Map<const Eigen::ArrayXd>(y + begin, count);
    outside = outside || ys.minCoeff<Eigen::PropagateNumbers>() < 0.0 || ys.maxCoeff<Eigen::PropagateNumbers>() >= H;
  }
  double drift2 = 0.0;
  if constexpr (Tracked) drift2 = std::max(0.0, Eigen::Map<const Eigen::ArrayXd>(drift + begin, count).maxCoeff());
  if (outside) {
    for (int i = begin; i < end; ++i) {
      if (x[i] < 0.0 || x[i] >= W) x[i] -= W * std::floor(x[i] / W);
      if constexpr (PeriodicY)
        if (y[i] < 0.0 || y[i] >= H) y[i] -= H * std::floor(y[i] / H);
      if constexpr (Tracked) {
        const double dx = minimum_image(x[i] - x0[i], W);
        const double dy = PeriodicY ? minimum_image(y[i] - y0[i], H) : y[i] - y0[i];
        drift2 = std::max(drift2, dx * dx + dy * dy);
      }
    }
  }
  return drift2;
}

// The same loop compiled for each vector path (vector_path.hpp): only loads,
// stores, + - * and selects per grain, and a max, so every path gives the same
// bits; the wider ones take a quarter to a half of the baseline's time.
#define GRANULAR_FIRST_HALF_ARGS                                                                                  \
  double *__restrict x, double *__restrict y, double *__restrict vx, double *__restrict vy,                     \
      double *__restrict pvx, double *__restrict pvy, double *__restrict drift, const double *__restrict fx,    \
      const double *__restrict fy, const double *__restrict inv_m, const double *__restrict x0,                 \
      const double *__restrict y0, const double W, const double H, const double dt, const double h, const int begin, \
      const int end
#define GRANULAR_FIRST_HALF_CALL x, y, vx, vy, pvx, pvy, drift, fx, fy, inv_m, x0, y0, W, H, dt, h, begin, end

template <bool Predicted, bool PeriodicY, bool Tracked>
double first_half_baseline(GRANULAR_FIRST_HALF_ARGS) {
  return first_half<Predicted, PeriodicY, Tracked>(GRANULAR_FIRST_HALF_CALL);
}
#if GRANULAR_X86_VECTOR_PATHS
template <bool Predicted, bool PeriodicY, bool Tracked>
[[gnu::target("avx2")]] double first_half_avx2(GRANULAR_FIRST_HALF_ARGS) {
  return first_half<Predicted, PeriodicY, Tracked>(GRANULAR_FIRST_HALF_CALL);
}
template <bool Predicted, bool PeriodicY, bool Tracked>
[[gnu::target("avx512f")]] double first_half_avx512(GRANULAR_FIRST_HALF_ARGS) {
  return first_half<Predicted, PeriodicY, Tracked>(GRANULAR_FIRST_HALF_CALL);
}
#endif

using FirstHalfPart = double (*)(GRANULAR_FIRST_HALF_ARGS);
#undef GRANULAR_FIRST_HALF_ARGS
#undef GRANULAR_FIRST_HALF_CALL

template <bool Predicted, bool PeriodicY, bool Tracked>
FirstHalfPart first_half_part(VectorPath path) {
#if GRANULAR_X86_VECTOR_PATHS
  if (path == VectorPath::Avx512) return &first_half_avx512<Predicted, PeriodicY, Tracked>;
  if (path == VectorPath::Avx2) return &first_half_avx2<Predicted, PeriodicY, Tracked>;
#endif
  (void)path;
  return &first_half_baseline<Predicted, PeriodicY, Tracked>;
}

template <bool Predicted, bool PeriodicY>
FirstHalfPart first_half_part(bool tracked, VectorPath path) {
  return tracked ? first_half_part<Predicted, PeriodicY, true>(path) : first_half_part<Predicted, PeriodicY, false>(path);
}

FirstHalfPart first_half_part(bool predicted, bool periodic_y, bool tracked, VectorPath path) {
  if (predicted)
    return periodic_y ? first_half_part<true, true>(tracked, path) : first_half_part<true, false>(tracked, path);
  return periodic_y ? first_half_part<false, true>(tracked, path) : first_half_part<false, false>(tracked, path);
}

}  // namespace

// The step's private parts (world.hpp says why they are behind a pointer).
struct World::Machinery {
  NeighbourList list;
  std::shared_ptr<ForceWorkspace> workspace;  // threads > 1 only; shared by copies
  ForceKernelChoice kernel_choice;
  ForceTotals totals;
  std::vector<std::vector<OnsetImpulse>> onsets;  // contact_onset = Crossing: the crossings found in each grain part
  ThreadPool* pool() const { return workspace ? workspace->pool.get() : nullptr; }
};

World::MachineryPtr::MachineryPtr() : p_(std::make_unique<Machinery>()) {}
// A moved-from world holds none (it may only be assigned to or destroyed).
World::MachineryPtr::MachineryPtr(const MachineryPtr& o)
    : p_(o.p_ ? std::make_unique<Machinery>(*o.p_) : std::make_unique<Machinery>()) {}
World::MachineryPtr::MachineryPtr(MachineryPtr&& o) noexcept = default;
World::MachineryPtr& World::MachineryPtr::operator=(const MachineryPtr& o) {
  if (this == &o) return *this;
  if (!o.p_) p_ = std::make_unique<Machinery>();
  else if (p_) *p_ = *o.p_;
  else p_ = std::make_unique<Machinery>(*o.p_);
  return *this;
}
World::MachineryPtr& World::MachineryPtr::operator=(MachineryPtr&& o) noexcept = default;
World::MachineryPtr::~MachineryPtr() = default;

const NeighbourList& World::neighbours() const { return m_->list; }
ForceKernelChoice& World::force_kernel_choice() { return m_->kernel_choice; }
std::vector<Contact> World::contacts() const { return find_contacts(s_, box_, m_->list, settings_.law); }

World::World(State s, Box box, WorldSettings settings)
    : s_(std::move(s)), box_(box), settings_(settings) {
  if (settings_.threads > 1) m_->workspace = std::make_shared<ForceWorkspace>(settings_.threads);
  m_->list.build(s_, box_, settings_.skin, m_->pool());
  m_->totals = compute_contact_forces(s_, box_, m_->list, settings_.law, s_.vx, s_.vy, true);
  last_dissipation_ = m_->totals.dissipation;
  kinetic_ = kinetic_sum();
  wall_load_ = granular::wall_load(s_);
  ledger_.kinetic = kinetic_;
  ledger_.potential = m_->totals.potential;
  ledger_.initial = ledger_.total();
}

World::World(State s, Box box, WorldSettings settings, const Counters& restore)
    : s_(std::move(s)), box_(box), settings_(settings) {
  if (settings_.threads > 1) m_->workspace = std::make_shared<ForceWorkspace>(settings_.threads);
  m_->list.build(s_, box_, settings_.skin, m_->pool());
  kinetic_ = kinetic_sum();
  wall_load_ = granular::wall_load(s_);
  time_ = restore.time;
  steps_ = restore.steps;
  ledger_ = restore.ledger;
  last_dissipation_ = restore.last_dissipation;
  m_->totals.potential = ledger_.potential;  // what the next wall move books its work against
  m_->totals.dissipation = last_dissipation_;
}

void World::step() { step(settings_.dt); }

void World::step(double dt) {
  step_dt_ = dt;
  const bool onsets = onsets_corrected();
  if (onsets) x_prev_ = s_.x, y_prev_ = s_.y;
  integrate_first_half();
  update_neighbours();
  compute_forces();
  integrate_second_half();
  if (onsets) correct_contact_onsets();
  update_walls();
  update_observables();
  time_ += step_dt_;
  ++steps_;
  ++profile_.steps;
}

// Seed 1.4-1.5 and the first half of 1.2-1.3: v(t + dt/2) = v(t) + a(t) dt/2,
// x(t + dt) = x(t) + v(t + dt/2) dt, which is the seed's x + v dt + a dt^2 / 2.
void World::integrate_first_half() {
  PhaseTimer timer(profile_.integrate);
  const int n = s_.n_free;
  const double h = 0.5 * step_dt_, dt = step_dt_;
  const bool predicted = settings_.damping != DampingVelocity::HalfStep;
  // The predicted velocity v(t) + a(t) dt needs a(t), which is still in f.
  // Walls keep velocity 0 in the tail of these arrays.
  if (predicted && damp_vx_.size() != s_.size()) damp_vx_.setZero(s_.size()), damp_vy_.setZero(s_.size());
  // One pass: kick, drift, wrap, and the displacement since the neighbour list
  // was built (what update_neighbours decides on), then the max of those in a
  // vector pass. Every grain on its own, so the parts of a threaded pass give the
  // serial pass's numbers bit for bit.
  double* pvx = predicted ? damp_vx_.data() : nullptr;
  double* pvy = predicted ? damp_vy_.data() : nullptr;
  const bool tracked = m_->list.valid() && m_->list.reference_x().size() == n;
  if (tracked && drift2_.size() != n) drift2_.resize(n);
  // A Lees-Edwards box keeps y unwrapped (state.hpp): the walls' pass wraps x alone.
  const bool wrap_y = box_.periodic_y && !box_.lees_edwards;
  const auto part = first_half_part(predicted, wrap_y, tracked, active_vector_path());
  auto run = [&](int begin, int end) {
    return part(s_.x.data(), s_.y.data(), s_.vx.data(), s_.vy.data(), pvx, pvy, drift2_.data(), s_.fx.data(),
                s_.fy.data(), s_.inv_mass.data(), m_->list.reference_x().data(), m_->list.reference_y().data(),
                box_.width, box_.height, dt, h, begin, end);
  };
  double drift2 = 0.0;
  for_grain_ranges([&](int k, int begin, int end) { part_max_[k] = run(begin, end); });
  for (double d : part_max_) drift2 = std::max(drift2, d);
  max_drift2_ = tracked ? drift2 : INFINITY;
}

template <class Part>
void World::for_grain_ranges(Part&& part) {
  part_max_.assign(static_cast<std::size_t>(grain_parts()), 0.0);
  for_grain_parts(part);
}

// Threads only where a part is long enough to pay for waking the pool.
int World::grain_parts() const { return m_->pool() && s_.n_free >= NeighbourList::kParallelGrains ? m_->pool()->size() : 1; }

void World::for_grain_parts(const std::function<void(int, int, int)>& part) const {
  const int n = s_.n_free, parts = grain_parts();
  if (parts == 1) return part(0, 0, n);
  m_->pool()->run([&](int k) {
    part(k, static_cast<int>(static_cast<long long>(n) * k / parts),
         static_cast<int>(static_cast<long long>(n) * (k + 1) / parts));
  });
}

double World::max_over_grains(const std::function<double(int, int)>& part) const {
  if (grain_parts() == 1) return part(0, s_.n_free);
  std::vector<double> each(static_cast<std::size_t>(grain_parts()));
  for_grain_parts([&](int k, int begin, int end) { each[k] = part(begin, end); });
  return *std::max_element(each.begin(), each.end());
}

double World::kinetic_sum() const {
  const auto sums = sums_over_grains<1>([&](int begin, int end) {
    const int c = end - begin;
    return std::array<double, 1>{
        (s_.mass.segment(begin, c) * (s_.vx.segment(begin, c).square() + s_.vy.segment(begin, c).square())).sum()};
  });
  return 0.5 * sums[0];
}

void World::update_neighbours() {
  PhaseTimer timer(profile_.neighbours);
  if (!m_->list.needs_rebuild(max_drift2_)) return;
  m_->list.build(s_, box_, settings_.skin, m_->pool());
  ++profile_.neighbour_builds;
}

void World::compute_forces() {
  PhaseTimer timer(profile_.forces);
  ContactLaw law = settings_.law;
  if (dashpot_suspended_) law.gamma_n = 0.0;  // set_dashpot_suspended: the springs alone
  // The faster of two kernels with the same bits, timed on this state now and then.
  const ForceKernelKind kernel = m_->kernel_choice.next();
  const auto t0 = std::chrono::steady_clock::now();
  const bool half_step = settings_.damping == DampingVelocity::HalfStep;
  m_->totals = compute_contact_forces(s_, box_, m_->list, law, half_step ? s_.vx : damp_vx_, half_step ? s_.vy : damp_vy_,
                                   settings_.ledger, m_->workspace.get(), kernel);
  m_->kernel_choice.record(kernel, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  add_poke(m_->totals);
}

World::PokePull World::poke_pull() const {
  if (!poke_.active()) return {};
  const int i = poke_.grain;
  const double dx = minimum_image(poke_.x - s_.x[i], box_.width);
  const double dy = box_.periodic_y ? minimum_image(poke_.y - s_.y[i], box_.height) : poke_.y - s_.y[i];
  const double k = poke_.stiffness, d = std::hypot(dx, dy);
  const double d_max = poke_.max_force / k;  // the stretch where the force reaches its bound
  if (d <= d_max) return {k * dx, k * dy, 0.5 * k * d * d};
  const double f = poke_.max_force / d;
  return {f * dx, f * dy, 0.5 * poke_.max_force * d_max + poke_.max_force * (d - d_max)};
}

void World::add_poke(ForceTotals& t) {
  if (!poke_.active()) return;
  const PokePull p = poke_pull();
  s_.fx[poke_.grain] += p.fx;
  s_.fy[poke_.grain] += p.fy;
  t.potential += p.energy;
}

double World::poke_force() const {
  const PokePull p = poke_pull();
  return std::hypot(p.fx, p.fy);
}

void World::set_poke(const Poke& p) {
  if (p.grain >= s_.n_free || (p.grain >= 0 && !(std::isfinite(p.stiffness) && p.stiffness >= 0.0 &&
                                                  p.max_force > 0.0 && std::isfinite(p.x) && std::isfinite(p.y)))) {
    throw Error(ErrorKind::Scene,
                fmt::format("poke: grain {} with stiffness {:.3g}, at most {:.3g}, at ({:.3g}, {:.3g}) refused: only free "
                            "grains (0 to {}) can be pulled, by a finite stiffness >= 0 and a bound > 0 on the force, "
                            "towards a finite point",
                            p.grain, p.stiffness, p.max_force, p.x, p.y, s_.n_free - 1));
  }
  // Take the old spring's force off, put the new one on, and book the energy change
  // (at fixed positions) as work done on the grains.
  const PokePull old = poke_pull();
  if (poke_.active()) s_.fx[poke_.grain] -= old.fx, s_.fy[poke_.grain] -= old.fy;
  const double before = old.energy;
  poke_ = p.grain >= 0 ? p : Poke{};
  ForceTotals added;
  add_poke(added);
  const double change = added.potential - before;
  m_->totals.potential += change;
  ledger_.potential += change;
  ledger_.external_work += change;
}

// Second half of the velocity-Verlet step (docs/physics.md, Time stepping): v(t + dt) = v(t + dt/2) + a(t + dt) dt/2.
void World::integrate_second_half() {
  PhaseTimer timer(profile_.integrate);
  const int n = s_.n_free;
  const double h = 0.5 * step_dt_;
  if (settings_.damping == DampingVelocity::Corrected) {
    half_vx_ = s_.vx.head(n);
    half_vy_ = s_.vy.head(n);
  }
  double* vx = s_.vx.data();
  double* vy = s_.vy.data();
  const double* fx = s_.fx.data();
  const double* fy = s_.fy.data();
  const double* inv_m = s_.inv_mass.data();
  for_grain_ranges([&](int, int begin, int end) {
    for (int i = begin; i < end; ++i) {
      vx[i] += h * fx[i] * inv_m[i];
      vy[i] += h * fy[i] * inv_m[i];
    }
  });
  if (settings_.damping == DampingVelocity::Corrected && settings_.law.gamma_n != 0.0 && !dashpot_suspended_) {
    // One corrector pass: the dashpot now sees v(t + dt) from the predictor.
    m_->totals = compute_contact_forces(s_, box_, m_->list, settings_.law, s_.vx, s_.vy, settings_.ledger, m_->workspace.get(),
                                     m_->kernel_choice.chosen());
    add_poke(m_->totals);
    s_.vx.head(n) = half_vx_ + h * s_.fx.head(n) * s_.inv_mass.head(n);
    s_.vy.head(n) = half_vy_ + h * s_.fy.head(n) * s_.inv_mass.head(n);
  }
}

// The step's contacts that began or ended between x_prev_ and x: each gets the
// impulse the whole-step force sampling missed (contact_onset.hpp). The search
// splits over the grain parts, the impulses are added in list order: the bits of
// one thread.
void World::correct_contact_onsets() {
  PhaseTimer timer(profile_.forces);
  m_->onsets.resize(static_cast<std::size_t>(grain_parts()));
  for_grain_parts([&](int k, int begin, int end) {
    m_->onsets[k].clear();
    find_contact_crossings(s_, box_, m_->list, settings_.law, x_prev_, y_prev_, step_dt_, begin, end, m_->onsets[k]);
  });
  onset_dissipation_ = 0.0;
  for (const auto& part : m_->onsets) onset_dissipation_ += apply_onset_impulses(s_, part);
}

// The divergence guard, part 1: grains through a wall (docs/physics.md, Boundaries).
//
// A free grain whose centre is past a wall row's centre line has gone through
// the wall. It is caught on the step it crosses, at no per-step cost: between two
// builds of the Verlet list no grain moves more than skin/2 from where it was at
// the build (needs_rebuild), so a grain farther than one skin from both rows when
// the guard last looked during this list's life cannot have reached a row. At
// each build the guard keeps the few grains within one skin of a row (in a normal
// packing none: a grain resting on the rough wall sits more than 0.5 above its
// row) and checks those every step. A full check every containment_interval steps
// (a vectorised min and max of y) stays as a backstop that does not rely on the
// list's rebuild rule. Moves of the top row are noted for the message.
void World::update_walls() {
  if (box_.periodic_y) return;  // no wall code in a periodic box
  PhaseTimer timer(profile_.walls);
  wall_load_ = granular::wall_load(s_);
  if (!guard_.walls_seen) {
    guard_.walls_seen = true;
    guard_.y_top_seen = box_.y_top;
  } else if (box_.y_top != guard_.y_top_seen) {
    guard_.last_jump = guard_.y_top_seen - box_.y_top;
    guard_.last_jump_step = steps_;
    guard_.y_top_seen = box_.y_top;
  }
  if (settings_.containment_interval <= 0) return;
  const double yb = box_.y_bottom, yt = box_.y_top;
  auto check = [&](int i) {
    if (!(s_.y[i] < yb) && !(s_.y[i] > yt)) return;
    const bool top = s_.y[i] > yt;
    std::string what = fmt::format("went through the {} wall (y = {:.6g}, past the centre line of its row at {:.6g})",
                                   top ? "top" : "bottom", s_.y[i], top ? yt : yb);
    if (guard_.last_jump_step >= 0 && guard_.last_jump > 0.0)
      what += fmt::format("; the top wall moved down by {:.4g} ({:.3g} of the smallest grain's radius) before step "
                          "{}: if that is the cause, use a smaller protocol.step or protocol.mode = \"affine\"",
                          guard_.last_jump, guard_.last_jump / s_.radius.head(s_.n_free).minCoeff(),
                          guard_.last_jump_step + 1);
    diverged(what, i);
  };
  const int n = s_.n_free;
  if (m_->list.builds() != guard_.builds_seen) {
    // One pass per build: the grains within one skin of a row (a grain past a
    // row is among them).
    const double margin = m_->list.skin();
    guard_.near_wall.clear();
    for (int i = 0; i < n; ++i)
      if (s_.y[i] - yb < margin || yt - s_.y[i] < margin) guard_.near_wall.push_back(i);
    guard_.builds_seen = m_->list.builds();
  } else if (steps_ % settings_.containment_interval == 0 && n > 0 &&
             (s_.y.head(n).minCoeff() < yb || s_.y.head(n).maxCoeff() > yt)) {
    for (int i = 0; i < n; ++i) check(i);  // the backstop found one: name it
  }
  for (int i : guard_.near_wall) check(i);
}

// The divergence guard, part 2: NaN (every step), and runaway energy against the
// energy ledger (every step, with the ledger on).
//
// The ledger books every energy input as work, and work is done only by external
// moves (wall jumps, affine steps); between moves the dashpots only take energy
// out. So after a move that leaves the grains with E_ref, exact dynamics has
// E = E_k + E_p falling, and E + D = E_ref, D the energy dissipated since. Two
// checks follow, each a few flops a step:
//  (a) E > (1 + tol) E_min + floor, E_min the least E since the move: energy that
//      rises without work. tol = 8 (omega0 dt)^2 within [0.1, 0.5], omega0 =
//      sqrt(k_n / m_ij,min) of the stiffest pair, is velocity Verlet's bounded
//      error with a wide margin: E differs from the conserved shadow energy by
//      (omega dt)^2 / 4 of the energy in a mode of frequency omega, and the
//      Conservation tests hold |E - E0| / E0 below (omega0 dt)^2. The cap, 0.5,
//      covers the stiffest mode at the largest dt scene validation accepts, where
//      omega_max dt stays near 1 (stability.hpp), so that mode's energy error is
//      below a quarter of its energy. Undamped runs heat slowly at a large dt
//      (build_scene warns; the README's long-run table), which (a) reports once it
//      is past tol.
//  (b) E + D > 2 E_ref + floor: the ledger's residual since the move exceeds all
//      the energy the move left. Just past the damped bound a stiff mode and the
//      half-step dashpot can settle into a cycle that holds E level while the
//      dashpot books more than E every few hundred steps, energy the integrator
//      makes up; (a) alone misses that. The half-step dashpot's error is a
//      fraction of beta dt < 1 of what it dissipates (the README's long-run table
//      gives the residual over cycles of compression), so a stable run stays far
//      below.
// The floor, 1e-9 (N + 1), is round-off. The guard's first form allowed twice the
// total work done since the start; after a sweep that is hundreds of times the
// energy left in a relaxed packing, so an unstable mode could grow that far before
// it was reported (bench_stability reports the guard's lag). A
// kinetic-energy check per grain could not fire earlier than (a): no grain's E_k
// exceeds E.
void World::update_observables() {
  PhaseTimer timer(profile_.observables);
  const int n = s_.n_free;
  kinetic_ = kinetic_sum();
  if (!std::isfinite(kinetic_)) {
    int bad = 0;
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(s_.vx[i]) || !std::isfinite(s_.vy[i]) || !std::isfinite(s_.x[i]) ||
          !std::isfinite(s_.y[i])) {
        bad = i;
        break;
      }
    diverged("has a non-finite position or velocity (NaN)", bad);
  }
  if (!settings_.ledger) return;
  // The ledger still holds the energies before this step: after a move, what the
  // move left (a move books its work, and nothing else does).
  if (!guard_.primed || ledger_.external_work != guard_.work_seen) {
    if (!guard_.primed) {
      double m_ij_min = 0.0, m_ij_max = 0.0;
      reduced_mass_range(s_, m_ij_min, m_ij_max);
      guard_.omega0 = std::sqrt(settings_.law.k_n / m_ij_min);
    }
    guard_.primed = true;
    guard_.energy_ref = guard_.energy_min = ledger_.total();
    guard_.dissipated_ref = ledger_.dissipated;
    guard_.work_seen = ledger_.external_work;
  }
  ledger_.kinetic = kinetic_;
  ledger_.potential = m_->totals.potential;
  ledger_.dissipated += 0.5 * step_dt_ * (last_dissipation_ + m_->totals.dissipation);
  if (onsets_corrected()) ledger_.dissipated += onset_dissipation_;
  last_dissipation_ = m_->totals.dissipation;
  const double e = ledger_.total();
  const double w = guard_.omega0 * step_dt_;
  const double tol = std::clamp(8.0 * w * w, 0.1, 0.5);
  const double floor = 1e-9 * (n + 1);
  const double taken = ledger_.dissipated - guard_.dissipated_ref;
  const bool rising = e > (1.0 + tol) * guard_.energy_min + floor;
  const bool unbooked = e + taken > 2.0 * guard_.energy_ref + floor;
  if (rising || unbooked) {
    int fastest = 0;
    double vmax = -1.0;
    for (int i = 0; i < n; ++i) {
      const double v2 = s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i];
      if (v2 > vmax) vmax = v2, fastest = i;
    }
    if (rising)
      diverged(fmt::format("is the fastest (|v| = {:.3g}) while the energy E_k + E_p = {:.6g} exceeds the energy "
                           "ledger's budget {:.6g}, {:.3g} times the least energy since the last wall move ({:.6g}; "
                           "no work was done since, and the dashpots only take energy): runaway energy",
                           std::sqrt(vmax), e, (1.0 + tol) * guard_.energy_min + floor, 1.0 + tol,
                           guard_.energy_min),
               fastest);
    diverged(fmt::format("is the fastest (|v| = {:.3g}) while the energy ledger does not balance: E_k + E_p = {:.6g} "
                         "plus {:.6g} dissipated since the last wall move exceeds twice the {:.6g} the move left "
                         "(residual {:.6g}): runaway energy",
                         std::sqrt(vmax), e, taken, guard_.energy_ref, e + taken - guard_.energy_ref),
             fastest);
  }
  guard_.energy_min = std::min(guard_.energy_min, e);
}

// Every divergence message names the step, the time, the grain, what went wrong
// with its values, and a time step to try: half the current one, and at most half
// the scene's stability bound (stability.hpp), with gamma_n's own limit when
// the dashpot is past it.
void World::diverged(const std::string& what, int grain) const {
  const ContactLaw& law = settings_.law;
  double m_ij_min = 0.0, m_ij_max = 0.0;
  reduced_mass_range(s_, m_ij_min, m_ij_max);
  const double dt = settings_.dt;
  const double bound = stability_bound(law.k_n, law.gamma_n, m_ij_min, settings_.damping);
  const double gamma_max = stability_gamma_bound(law.k_n, dt, m_ij_min, settings_.damping);
  const double t_col = collision_time(law.k_n, law.gamma_n, m_ij_min);
  const bool dt_ok = std::isfinite(dt) && dt > 0.0;
  const double suggest = dt_ok ? std::min(0.5 * dt, 0.5 * bound) : 0.5 * bound;
  const std::string step_dt = step_dt_ != dt ? fmt::format(" (this step: {:.6g})", step_dt_) : "";
  const std::string gamma =
      law.gamma_n > gamma_max && gamma_max > 0.0
          ? fmt::format(", or contact.gamma_n <= {:.4g} (gamma_n dt = {:.3g} is past the dashpot's limit)",
                        0.999 * gamma_max, law.gamma_n * dt)
          : "";
  throw Error(ErrorKind::Divergence,
              fmt::format("step {} (t = {:.6g}): grain {} {}. The integration is unstable: time.dt = {:.6g}{} is {} "
                          "this scene's stability bound {:.6g} ({:.3g} of it; smallest pair: reduced mass {:.4g}, "
                          "t_col = {:.4g}); try time.dt = {:.4g} (time.dt_fraction = {:.3g}){}, or a smaller "
                          "protocol.step.",
                          steps_ + 1, time_ + step_dt_, grain, what, dt, step_dt,
                          !dt_ok ? "not a step for" : dt >= bound ? "above" : "below", bound, dt / bound, m_ij_min,
                          t_col, suggest, suggest / t_col, gamma));
}

void World::blend_velocities(double a, double b) {
  const double before = kinetic_;
  for_grain_ranges([&](int, int begin, int end) {
    const int c = end - begin;
    s_.vx.segment(begin, c) = a * s_.vx.segment(begin, c) + b * s_.fx.segment(begin, c) * s_.inv_mass.segment(begin, c);
    s_.vy.segment(begin, c) = a * s_.vy.segment(begin, c) + b * s_.fy.segment(begin, c) * s_.inv_mass.segment(begin, c);
  });
  kinetic_ = kinetic_sum();
  if (!settings_.ledger) return;
  // Not work done by a force in the model: energy taken out of the grains (FIRE's
  // mass-weighted mixing never raises the kinetic energy, its reset zeroes it),
  // booked with the dashpots'.
  ledger_.dissipated += before - kinetic_;
  ledger_.kinetic = kinetic_;
}

void World::refresh_after_move() {
  const double before = m_->totals.potential;
  m_->list.build(s_, box_, settings_.skin, m_->pool());
  m_->totals = compute_contact_forces(s_, box_, m_->list, settings_.law, s_.vx, s_.vy, true);
  add_poke(m_->totals);
  last_dissipation_ = m_->totals.dissipation;
  wall_load_ = granular::wall_load(s_);
  // Positions jumped with velocities unchanged: the work done is the jump in E_p.
  ledger_.external_work += m_->totals.potential - before;
  ledger_.potential = m_->totals.potential;
}

void World::move_top_wall(double y_top) {
  granular::move_top_wall(s_, box_, y_top);
  refresh_after_move();
}

void World::scale_affine(double sx, double sy) {
  const int n = s_.n_free;
  if (box_.periodic_y) {
    box_.width *= sx;
    box_.height *= sy;
    box_.shear_x *= sx;  // the image lattice's vector (shear_x, H) deforms with the grains
    s_.x.head(n) *= sx;
    s_.y.head(n) *= sy;
  } else {
    // x stays periodic with W; y is rescaled about the bottom row with the top row.
    s_.y.head(n) = box_.y_bottom + (s_.y.head(n) - box_.y_bottom) * sy;
    granular::move_top_wall(s_, box_, box_.y_bottom + (box_.y_top - box_.y_bottom) * sy);
  }
  refresh_after_move();
}

void World::shift_top_wall(double dx) {
  if (box_.periodic_y) throw Error(ErrorKind::Scene, "a periodic box has no top wall to move");
  granular::shift_top_wall(s_, box_, dx);
  refresh_after_move();
}

void World::shear_affine(double gamma) {
  if (!box_.periodic_y)
    throw Error(ErrorKind::Scene, "a simple shear of the cell needs a periodic box (box.boundary = \"periodic\")");
  const int n = s_.n_free;
  box_.lees_edwards = true;
  // Relative to the cell's lower edge, where the sheared images meet the box.
  s_.x.head(n) += gamma * s_.y.head(n);
  box_.shear_x += gamma * box_.height;
  for (int i = 0; i < n; ++i) s_.x[i] -= box_.width * std::floor(s_.x[i] / box_.width);
  refresh_after_move();
}


void reduced_mass_range(const State& s, double& m_ij_min, double& m_ij_max) {
  const int n = s.n_free;
  double lo1 = INFINITY, lo2 = INFINITY, hi1 = 0, hi2 = 0, wall_lo = INFINITY, wall_hi = 0;
  for (int i = 0; i < n; ++i) {
    const double m = s.mass[i];
    if (m < lo1) lo2 = lo1, lo1 = m; else if (m < lo2) lo2 = m;
    if (m > hi1) hi2 = hi1, hi1 = m; else if (m > hi2) hi2 = m;
  }
  for (int i = n; i < s.size(); ++i) wall_lo = std::min(wall_lo, s.mass[i]), wall_hi = std::max(wall_hi, s.mass[i]);
  auto red = [](double a, double b) { return a * b / (a + b); };
  m_ij_min = INFINITY;
  m_ij_max = 0.0;
  if (n >= 2) m_ij_min = red(lo1, lo2), m_ij_max = red(hi1, hi2);
  if (wall_hi > 0) {
    m_ij_min = std::min(m_ij_min, red(lo1, wall_lo));
    m_ij_max = std::max(m_ij_max, red(hi1, wall_hi));
  }
  if (!std::isfinite(m_ij_min)) m_ij_min = m_ij_max = lo1;  // a lone grain in a periodic box: its own mass
}

double smallest_pair_collision_time(const State& s, const ContactLaw& law) {
  if (s.n_free == 0) return std::numeric_limits<double>::infinity();
  double m_ij_min = 0, m_ij_max = 0;
  reduced_mass_range(s, m_ij_min, m_ij_max);
  return collision_time(law.k_n, law.gamma_n, m_ij_min);
}

}  // namespace granular
