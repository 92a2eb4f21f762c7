#include "forces.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "force_kernels.hpp"
#include "vector_path.hpp"

namespace granular {
namespace {

// One kernel, specialised at compile time for what the scene needs: a periodic y
// axis, a dashpot at all (gamma = 0 skips it), the non-attractive clamp, and the
// energy sums. The branch on the pair list is the only data-dependent one.
//
// It sums the pairs of free grains [i_begin, i_end) into fx, fy (zeroed by the
// caller), so that threads can each take a range into a buffer of their own.
template <bool PeriodicY, bool Sheared, bool Damped, bool Clamp, bool Totals>
ForceTotals kernel(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                   const Eigen::ArrayXd& vx_a, const Eigen::ArrayXd& vy_a, int i_begin, int i_end, double* fx,
                   double* fy) {
  ForceTotals t;
  const double k = law.k_n, g = law.gamma_n;
  const auto [start, partner, x, y, rad, mass, vx, vy] = detail::KernelArrays(s, list, vx_a, vy_a);

  for (int i = i_begin; i < i_end; ++i) {
    const double xi = x[i], yi = y[i], ri = rad[i], mi = mass[i];
    const double vxi = vx[i], vyi = vy[i];
    double fxi = 0.0, fyi = 0.0;
    for (int m = start[i]; m < start[i + 1]; ++m) {
      const int j = partner[m];
      double dx = xi - x[j], dy = yi - y[j];
      if constexpr (Sheared) {
        sheared_separation(box, dx, dy);
      } else {
        dx = minimum_image(dx, box.width);
        if constexpr (PeriodicY) dy = minimum_image(dy, box.height);
      }
      const double reach = ri + rad[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= reach * reach) continue;
      const double r = std::sqrt(r2);
      const double overlap = reach - r;  // delta > 0: touching (docs/physics.md, The contact force: the sign)
      // n points from j to i. Coincident centres have no direction: pick +y
      // rather than divide by zero.
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      const double nx = r > 0.0 ? dx * inv_r : 0.0;
      const double ny = r > 0.0 ? dy * inv_r : 1.0;
      double v_n = 0.0, m_ij = 0.0;
      if constexpr (Damped) {
        // The true normal projection v_n = (v_i - v_j) . n. The seed's Appendix B
        // damps rel_vel_x * nx and rel_vel_y * ny separately, which is not it.
        v_n = (vxi - vx[j]) * nx + (vyi - vy[j]) * ny;
        m_ij = reduced_mass(mi, mass[j]);
      }
      const double f = normal_force<Damped, Clamp>(k, g, overlap, v_n, m_ij);
      const double fxp = f * nx, fyp = f * ny;
      fxi += fxp;
      fyi += fyp;
      fx[j] -= fxp;  // Newton's third law
      fy[j] -= fyp;
      if constexpr (Totals) {
        const double spring = k * overlap;
        t.potential += 0.5 * spring * overlap;
        t.dissipation -= (f - spring) * v_n;
        ++t.contacts;
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
  }
  return t;
}

struct Range {
  int begin, end;
  double* fx;
  double* fy;
};

template <bool PeriodicY, bool Sheared, bool Damped, bool Clamp>
ForceTotals dispatch_totals(const State& s, const Box& b, const NeighbourList& l, const ContactLaw& law,
                            const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy, bool totals, const Range& r) {
  return totals ? kernel<PeriodicY, Sheared, Damped, Clamp, true>(s, b, l, law, vx, vy, r.begin, r.end, r.fx, r.fy)
                : kernel<PeriodicY, Sheared, Damped, Clamp, false>(s, b, l, law, vx, vy, r.begin, r.end, r.fx, r.fy);
}

template <bool PeriodicY, bool Sheared = false>
ForceTotals dispatch_law(const State& s, const Box& b, const NeighbourList& l, const ContactLaw& law,
                         const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy, bool totals, const Range& r) {
  if (law.gamma_n == 0.0) return dispatch_totals<PeriodicY, Sheared, false, false>(s, b, l, law, vx, vy, totals, r);
  if (law.non_attractive) return dispatch_totals<PeriodicY, Sheared, true, true>(s, b, l, law, vx, vy, totals, r);
  return dispatch_totals<PeriodicY, Sheared, true, false>(s, b, l, law, vx, vy, totals, r);
}

// FourLane on an AVX2 or AVX-512 path: the four-lane kernel (forces_four_lanes.cpp);
// Scalar, or the baseline path: the scalar kernel above. Both give the same bits,
// so the World picks whichever its timing finds faster (force_kernel_choice.hpp).
ForceTotals dispatch(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                     const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy, bool totals, const Range& r,
                     ForceKernelKind kernel) {
  // A Lees-Edwards box (the moduli's finite-strain check) takes the scalar kernel.
  if (box.lees_edwards) return dispatch_law<true, true>(s, box, list, law, vx, vy, totals, r);
  if (kernel == ForceKernelKind::FourLane && active_vector_path() != VectorPath::Baseline) {
    const bool damped = law.gamma_n != 0.0;
    if (const auto four = detail::four_lane_kernel(box.periodic_y, damped, damped && law.non_attractive, totals))
      return four(s, box, list, law, vx, vy, r.begin, r.end, r.fx, r.fy);
  }
  return box.periodic_y ? dispatch_law<true>(s, box, list, law, vx, vy, totals, r)
                        : dispatch_law<false>(s, box, list, law, vx, vy, totals, r);
}

}  // namespace

ForceWorkspace::ForceWorkspace(int threads) : pool(std::make_unique<ThreadPool>(std::max(1, threads))) {}
ForceWorkspace::~ForceWorkspace() = default;

ForceTotals compute_contact_forces(State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law, const Eigen::ArrayXd& vx,
                                   const Eigen::ArrayXd& vy, bool want_totals, ForceWorkspace* workspace,
                                   ForceKernelKind kernel) {
  // Threads only where each has enough pairs to pay for waking the pool and
  // adding its buffer: below that, one thread's sums (the same bits as 1 thread).
  const int threads = workspace && list.pair_count() >= kParallelPairs ? workspace->pool->size() : 1;
  if (threads == 1) {
    s.fx.setZero();
    s.fy.setZero();
    return dispatch(s, box, list, law, vx, vy, want_totals, Range{0, s.n_free, s.fx.data(), s.fy.data()}, kernel);
  }

  // Thread 0 sums into the state, thread k > 0 into buffer k - 1; ranges of free
  // grains hold equal numbers of listed pairs. Buffers are added in thread order.
  ForceWorkspace& w = *workspace;
  const int n = s.size();
  w.fx.resize(threads - 1);
  w.fy.resize(threads - 1);
  w.totals.assign(threads, ForceTotals{});
  std::vector<int> bounds(threads + 1, s.n_free);
  bounds[0] = 0;
  const auto& start = list.start();
  for (int k = 1; k < threads; ++k) {
    const long long target = static_cast<long long>(list.pair_count()) * k / threads;
    bounds[k] = static_cast<int>(std::lower_bound(start.begin(), start.begin() + s.n_free + 1, target) - start.begin());
    bounds[k] = std::clamp(bounds[k], bounds[k - 1], s.n_free);
  }
  // From kParallelGrains particles on, the zeroing and the buffers' addition are
  // split over the threads too (by particle index: each element gets the same
  // additions in the same order on any thread); below, two more wake-ups of the
  // pool would cost more than the passes.
  const bool split_all = n >= NeighbourList::kParallelGrains;
  auto slice = [&](int k) {
    const int begin = static_cast<int>(static_cast<long long>(n) * k / threads);
    return std::pair<int, int>{begin, static_cast<int>(static_cast<long long>(n) * (k + 1) / threads) - begin};
  };
  if (split_all) {
    w.pool->run([&](int k) {
      const auto [begin, count] = slice(k);
      s.fx.segment(begin, count).setZero();
      s.fy.segment(begin, count).setZero();
      if (k > 0) w.fx[k - 1].setZero(n), w.fy[k - 1].setZero(n);
    });
  } else {
    s.fx.setZero();
    s.fy.setZero();
  }
  w.pool->run([&](int k) {
    if (!split_all && k > 0) w.fx[k - 1].setZero(n), w.fy[k - 1].setZero(n);
    double* fx = k > 0 ? w.fx[k - 1].data() : s.fx.data();
    double* fy = k > 0 ? w.fy[k - 1].data() : s.fy.data();
    w.totals[k] = dispatch(s, box, list, law, vx, vy, want_totals, Range{bounds[k], bounds[k + 1], fx, fy}, kernel);
  });
  auto add_buffers = [&](int k) {
    const auto [begin, count] = slice(k);
    for (int b = 0; b + 1 < threads; ++b) {
      s.fx.segment(begin, count) += w.fx[b].segment(begin, count);
      s.fy.segment(begin, count) += w.fy[b].segment(begin, count);
    }
  };
  if (split_all) {
    w.pool->run(add_buffers);
  } else {
    for (int k = 0; k < threads; ++k) add_buffers(k);
  }
  ForceTotals t;
  for (int k = 0; k < threads; ++k) {
    t.potential += w.totals[k].potential;
    t.dissipation += w.totals[k].dissipation;
    t.contacts += w.totals[k].contacts;
  }
  return t;
}

std::vector<Contact> find_contacts(const State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law) {
  std::vector<Contact> out;
  const auto& start = list.start();
  const auto& partner = list.partner();
  for (int i = 0; i < s.n_free; ++i) {
    for (int m = start[i]; m < start[i + 1]; ++m) {
      const int j = partner[m];
      double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      if (box.lees_edwards) {
        sheared_separation(box, dx, dy);
      } else {
        dx = minimum_image(dx, box.width);
        if (box.periodic_y) dy = minimum_image(dy, box.height);
      }
      const double reach = s.radius[i] + s.radius[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= reach * reach) continue;
      const double r = std::sqrt(r2);
      Contact c;
      c.i = i;
      c.j = j;
      c.overlap = reach - r;
      c.nx = r > 0.0 ? dx / r : 0.0;
      c.ny = r > 0.0 ? dy / r : 1.0;
      c.branch_x = dx;
      c.branch_y = dy;
      const double v_n = (s.vx[i] - s.vx[j]) * c.nx + (s.vy[i] - s.vy[j]) * c.ny;
      c.force = law.normal_force(c.overlap, v_n, law.reduced_mass(s.mass[i], s.mass[j]));
      out.push_back(c);
    }
  }
  return out;
}

}  // namespace granular
