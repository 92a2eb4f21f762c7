#include "granular/forces.hpp"

#include <cmath>

namespace granular {
namespace {

// One kernel, specialised at compile time for what the scene needs: a periodic y
// axis, a dashpot at all (gamma = 0 skips it), the non-attractive clamp, and the
// energy sums. The branch on the pair list is the only data-dependent one.
template <bool PeriodicY, bool Damped, bool Clamp, bool Totals>
ForceTotals kernel(State& s, const Box& box, const NeighbourList& list, const ContactLaw& law,
                   const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy) {
  ForceTotals t;
  const int n_free = s.n_free;
  const double W = box.width, H = box.height;
  const double k = law.k_n, g = law.gamma_n;
  const int* start = list.start().data();
  const int* partner = list.partner().data();
  const double* x = s.x.data();
  const double* y = s.y.data();
  const double* rad = s.radius.data();
  const double* mass = s.mass.data();
  double* fx = s.fx.data();
  double* fy = s.fy.data();
  s.fx.setZero();
  s.fy.setZero();

  for (int i = 0; i < n_free; ++i) {
    const double xi = x[i], yi = y[i], ri = rad[i], mi = mass[i];
    const double vxi = vx[i], vyi = vy[i];
    double fxi = 0.0, fyi = 0.0;
    for (int m = start[i]; m < start[i + 1]; ++m) {
      const int j = partner[m];
      const double dx = minimum_image(xi - x[j], W);
      double dy = yi - y[j];
      if constexpr (PeriodicY) dy = minimum_image(dy, H);
      const double reach = ri + rad[j];
      const double r2 = dx * dx + dy * dy;
      if (r2 >= reach * reach) continue;
      const double r = std::sqrt(r2);
      const double overlap = reach - r;  // delta > 0: touching (physics.md fixes seed 1.1's sign)
      // n points from j to i. Coincident centres have no direction: pick +y
      // rather than divide by zero.
      const double inv_r = r > 0.0 ? 1.0 / r : 0.0;
      const double nx = r > 0.0 ? dx * inv_r : 0.0;
      const double ny = r > 0.0 ? dy * inv_r : 1.0;
      const double spring = k * overlap;
      double f = spring;
      double v_n = 0.0;
      if constexpr (Damped) {
        // The true normal projection v_n = (v_i - v_j) . n. The seed's Appendix B
        // damps rel_vel_x * nx and rel_vel_y * ny separately, which is not it.
        v_n = (vxi - vx[j]) * nx + (vyi - vy[j]) * ny;
        const double m_ij = mi * mass[j] / (mi + mass[j]);  // reduced ("harmonic") mass
        f -= g * m_ij * v_n;
      }
      if constexpr (Clamp) f = f < 0.0 ? 0.0 : f;
      const double fxp = f * nx, fyp = f * ny;
      fxi += fxp;
      fyi += fyp;
      fx[j] -= fxp;  // Newton's third law, seed 1.8-1.9
      fy[j] -= fyp;
      if constexpr (Totals) {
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

template <bool PeriodicY, bool Damped, bool Clamp>
ForceTotals dispatch_totals(State& s, const Box& b, const NeighbourList& l, const ContactLaw& law,
                            const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy, bool totals) {
  return totals ? kernel<PeriodicY, Damped, Clamp, true>(s, b, l, law, vx, vy)
                : kernel<PeriodicY, Damped, Clamp, false>(s, b, l, law, vx, vy);
}

template <bool PeriodicY>
ForceTotals dispatch_law(State& s, const Box& b, const NeighbourList& l, const ContactLaw& law,
                         const Eigen::ArrayXd& vx, const Eigen::ArrayXd& vy, bool totals) {
  if (law.gamma_n == 0.0) return dispatch_totals<PeriodicY, false, false>(s, b, l, law, vx, vy, totals);
  if (law.non_attractive) return dispatch_totals<PeriodicY, true, true>(s, b, l, law, vx, vy, totals);
  return dispatch_totals<PeriodicY, true, false>(s, b, l, law, vx, vy, totals);
}

}  // namespace

ForceTotals compute_contact_forces(State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law, const Eigen::ArrayXd& vx,
                                   const Eigen::ArrayXd& vy, bool want_totals) {
  return box.periodic_y ? dispatch_law<true>(s, box, list, law, vx, vy, want_totals)
                        : dispatch_law<false>(s, box, list, law, vx, vy, want_totals);
}

std::vector<Contact> find_contacts(const State& s, const Box& box, const NeighbourList& list,
                                   const ContactLaw& law) {
  std::vector<Contact> out;
  const auto& start = list.start();
  const auto& partner = list.partner();
  for (int i = 0; i < s.n_free; ++i) {
    for (int m = start[i]; m < start[i + 1]; ++m) {
      const int j = partner[m];
      const double dx = minimum_image(s.x[i] - s.x[j], box.width);
      double dy = s.y[i] - s.y[j];
      if (box.periodic_y) dy = minimum_image(dy, box.height);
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
