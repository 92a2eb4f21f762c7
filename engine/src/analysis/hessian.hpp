// The Hessian of a state at rest: the stiffness of its backbone under small
// displacements (linear response; docs/mechanics.md).
//
// Design note. E_p = sum over contacts of u(r) = 1/2 k_n (sigma - r)^2, r the
// centre distance. About a configuration, the second derivative of one bond's
// energy with respect to its separation vector is
//   K = u''(r) n n^T + (u'(r) / r)(I - n n^T) = k_n n n^T - (f / r)(I - n n^T),
// f = k_n delta the bond's compressive force: a compressed bond is softer across
// than along (the tension term; dropping it makes every packing too stiff in
// shear). The backbone is what find_rattlers leaves (rattlers carry no load at
// rest and would add zero modes); a free-wall bond ties its grain to a held wall
// particle. Degrees of freedom: slot s of the backbone has rows 2s (x), 2s+1 (y).
// A Hessian is built from the springs alone (k_n delta): at rest the dashpot
// force vanishes.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "granular/contact.hpp"
#include "granular/rattlers.hpp"
#include "granular/state.hpp"

namespace granular {

struct HessianBond {
  int a = -1, b = -1;          // backbone slots of i and j; b = -1: j is a wall particle (held)
  int i = 0, j = 0;            // particle indices in State order (i free)
  double rx = 0.0, ry = 0.0;   // branch x_i - x_j, minimum image
  double length = 0.0, force = 0.0;  // r and f = k_n delta
  double kxx = 0.0, kxy = 0.0, kyy = 0.0;  // K, symmetric
  bool top_wall = false;       // j belongs to the top row
};

struct Hessian {
  std::vector<int> grains;    // slot -> free grain
  std::vector<int> slot_of;   // free grain -> slot, -1 for a rattler
  std::vector<HessianBond> bonds;
  Eigen::SparseMatrix<double> matrix;  // 2 N' x 2 N', lower and upper triangles both stored
  int dofs() const { return 2 * static_cast<int>(grains.size()); }
};

// Over the backbone of `rattlers` (find_rattlers of the same contacts); walls held.
Hessian build_hessian(const State& s, const std::vector<Contact>& contacts, const Rattlers& rattlers, double k_n);

// The bond's energy second derivative along a separation change (ax, ay): a^T K a.
inline double bond_quadratic(const HessianBond& b, double ax, double ay) {
  return b.kxx * ax * ax + 2.0 * b.kxy * ax * ay + b.kyy * ay * ay;
}

}  // namespace granular
