#include "contact_onset.hpp"

#include <algorithm>
#include <cmath>

namespace granular {
namespace {

// The force kernel's separation of i from j (forces.cpp), operation for operation,
// so that "touching" here is what the kernel decided on the same positions.
template <bool PeriodicY, bool Sheared>
inline void separation(const Box& box, double& dx, double& dy) {
  if constexpr (Sheared) {
    sheared_separation(box, dx, dy);
  } else {
    dx = minimum_image(dx, box.width);
    if constexpr (PeriodicY) dy = minimum_image(dy, box.height);
  }
}

// The fraction u in [0, 1] of the drift at which |d0 + u w| = R, from the roots of
// |w|^2 u^2 + 2 (d0 . w) u + |d0|^2 - R^2 = 0 in the forms without cancellation:
// entering (|d0| >= R) the smaller root, leaving the larger.
double crossing_fraction(double d0x, double d0y, double wx, double wy, double reach, bool entering) {
  const double a = wx * wx + wy * wy, b = 2.0 * (d0x * wx + d0y * wy), c = d0x * d0x + d0y * d0y - reach * reach;
  const double root = std::sqrt(std::max(0.0, b * b - 4.0 * a * c));
  const double den = entering ? root - b : root + b;
  const double u = den > 0.0 ? (entering ? 2.0 * c : -2.0 * c) / den : (entering ? 0.0 : 1.0);
  return std::clamp(u, 0.0, 1.0);
}

// The search, specialised like the force kernel: per listed pair the two
// separations and a compare, the rare crossing handled apart.
template <bool PeriodicY, bool Sheared>
void find_crossings(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                    const Eigen::ArrayXd& x_prev, const Eigen::ArrayXd& y_prev, double dt, int i_begin, int i_end,
                    std::vector<OnsetImpulse>& out) {
  const int* __restrict start = list.start().data();
  const int* __restrict partner = list.partner().data();
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict xp = x_prev.data();
  const double* __restrict yp = y_prev.data();
  const double* __restrict rad = s.radius.data();
  for (int i = i_begin; i < i_end; ++i) {
    const double xi = x[i], yi = y[i], xpi = xp[i], ypi = yp[i], ri = rad[i];
    for (int m = start[i]; m < start[i + 1]; ++m) {
      const int j = partner[m];
      const double reach = ri + rad[j];
      double dx = xi - x[j], dy = yi - y[j];
      separation<PeriodicY, Sheared>(box, dx, dy);
      double px = xpi - xp[j], py = ypi - yp[j];
      separation<PeriodicY, Sheared>(box, px, py);
      const bool now = !(dx * dx + dy * dy >= reach * reach);
      const bool before = !(px * px + py * py >= reach * reach);
      if (now == before) [[likely]]
        continue;
      // The drift moved the pair's separation from p to d along a straight line.
      const double wx = dx - px, wy = dy - py;
      const double u = crossing_fraction(px, py, wx, wy, reach, now);
      const double nx = (px + u * wx) / reach, ny = (py + u * wy) / reach;
      const double v_n = (wx * nx + wy * ny) / dt;  // the drift's relative velocity along n
      // At zero overlap the spring is 0: the force there is the dashpot's (or 0
      // where the clamp holds it). It switches on at onset, off at the end.
      const double f = law.normal_force(0.0, v_n, reduced_mass(s.mass[i], s.mass[j]));
      const double jump = now ? f : -f;
      // The impulse the step missed: the jump acted for (1 - u) dt, not dt/2.
      const double w = dt * (0.5 - u);
      out.push_back({i, j, w * jump * nx, w * jump * ny, -w * jump * v_n});
    }
  }
}

}  // namespace

void find_contact_crossings(const State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                            const Eigen::ArrayXd& x_prev, const Eigen::ArrayXd& y_prev, double dt, int i_begin,
                            int i_end, std::vector<OnsetImpulse>& out) {
  if (box.lees_edwards) return find_crossings<true, true>(s, box, list, law, x_prev, y_prev, dt, i_begin, i_end, out);
  if (box.periodic_y) return find_crossings<true, false>(s, box, list, law, x_prev, y_prev, dt, i_begin, i_end, out);
  find_crossings<false, false>(s, box, list, law, x_prev, y_prev, dt, i_begin, i_end, out);
}

double apply_onset_impulses(State& s, const std::vector<OnsetImpulse>& impulses) {
  double dissipation = 0.0;
  for (const OnsetImpulse& p : impulses) {
    s.vx[p.i] += p.px * s.inv_mass[p.i];
    s.vy[p.i] += p.py * s.inv_mass[p.i];
    if (p.j < s.n_free) {
      s.vx[p.j] -= p.px * s.inv_mass[p.j];
      s.vy[p.j] -= p.py * s.inv_mass[p.j];
    }
    dissipation += p.dissipation;
  }
  return dissipation;
}

}  // namespace granular
