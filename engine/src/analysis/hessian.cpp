#include "hessian.hpp"

#include <cmath>

namespace granular {

Hessian build_hessian(const State& s, const std::vector<Contact>& contacts, const Rattlers& rattlers, double k_n) {
  Hessian h;
  const int n = s.n_free;
  h.slot_of.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const bool rattler = !rattlers.is_rattler.empty() && rattlers.is_rattler[i];
    if (!rattler) h.slot_of[i] = static_cast<int>(h.grains.size()), h.grains.push_back(i);
  }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(contacts.size() * 16);
  auto block = [&t](int p, int q, double sign, const HessianBond& b) {
    t.emplace_back(2 * p, 2 * q, sign * b.kxx);
    t.emplace_back(2 * p, 2 * q + 1, sign * b.kxy);
    t.emplace_back(2 * p + 1, 2 * q, sign * b.kxy);
    t.emplace_back(2 * p + 1, 2 * q + 1, sign * b.kyy);
  };
  for (const Contact& c : contacts) {
    const int a = h.slot_of[c.i];
    const bool wall = c.j >= n;
    const int b = wall ? -1 : h.slot_of[c.j];
    if (a < 0 || (!wall && b < 0)) continue;  // a bond to a rattler carries nothing at rest
    HessianBond bond;
    bond.a = a;
    bond.b = b;
    bond.i = c.i;
    bond.j = c.j;
    bond.rx = c.branch_x;
    bond.ry = c.branch_y;
    bond.length = std::hypot(c.branch_x, c.branch_y);
    bond.force = k_n * c.overlap;
    bond.top_wall = wall && s.kind[c.j] == GrainKind::Top;
    // K = k n n^T - (f / r)(I - n n^T); coincident centres (r = 0) have no
    // direction and no tension term.
    const double t_over_r = bond.length > 0.0 ? bond.force / bond.length : 0.0;
    bond.kxx = k_n * c.nx * c.nx - t_over_r * (1.0 - c.nx * c.nx);
    bond.kyy = k_n * c.ny * c.ny - t_over_r * (1.0 - c.ny * c.ny);
    bond.kxy = (k_n + t_over_r) * c.nx * c.ny;
    block(a, a, 1.0, bond);
    if (!wall) {
      block(b, b, 1.0, bond);
      block(a, b, -1.0, bond);
      block(b, a, -1.0, bond);
    }
    h.bonds.push_back(bond);
  }
  const int dofs = h.dofs();
  h.matrix.resize(dofs, dofs);
  h.matrix.setFromTriplets(t.begin(), t.end());
  return h;
}

}  // namespace granular
