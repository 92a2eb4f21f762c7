// Elastic moduli of a state at rest by linear response (docs/mechanics.md).
//
// Design note. A homogeneous strain e first moves every grain affinely; a bond's
// separation then changes by a = dr/de (bulk: a = r; simple shear x += e y:
// a = (r_y, 0); pure shear x (1 + e), y (1 - e): a = (r_x, -r_y)). That puts a
// force Xi = dF/de on the grains (Xi_i = sum_j K_ij a_ij), against which they
// relax by u = -H^-1 Xi: the non-affine part. So
//   d2E/de2 = sum_bonds a^T K a  -  Xi^T H^-1 Xi.
// Stress-strain moduli of a state under pressure P in a cell of area A (the
// derivative of the Cauchy stress the virial measures, which a finite strain
// measures too; derivation in docs/mechanics.md):
//   B = (d2E/de2|bulk + 2 A P) / (4 A),  G_simple = d2E/dg2 / A,
//   G_pure = d2E/de2|pure / (4 A) - P / 2.
// Between walls the strain is the top wall's move (walls held, x periodic): a
// normal (down) and a tangential displacement d of the top row give
// d2E/dd2 = sum_top bonds a^T K a - Xi^T H^-1 Xi with a = (0, 1) or (1, 0), and
// the stiffnesses per unit length of wall, d2E/dd2 / W = dL/dd / W, L the wall's
// load.
//   The solve. H is factorised once (LDL^T, Eigen's simplicial with an AMD
// ordering; CHOLMOD's supernodal Cholesky on request, slower at the sizes
// measured) and all strains are solved against it. In a periodic box
// the two translations are zero modes of H; Xi is orthogonal to them (its forces
// sum to zero), so one backbone grain is pinned, which removes them and changes
// nothing else. The inertia of the factorisation (Sylvester's law: D's signs are
// H's eigenvalues' signs) counts negative modes: such a state is unstable, a
// saddle, and its moduli are reported as computed, never clipped; a zero pivot
// (a floppy mode beyond the trivial ones) makes the moduli undefined (NaN), with
// a note. With no backbone nothing is rigid: every modulus is 0 by definition.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "granular/contact.hpp"
#include "granular/state.hpp"

namespace granular {

class World;
struct Hessian;  // hessian.hpp, beside the analysis sources

enum class ModuliSolver { Auto, Simplicial, Cholmod };

struct ElasticModuli {
  bool periodic = false;
  int grains = 0, backbone = 0;
  long long bonds = 0;
  double area = 0.0;      // periodic: the cell's; walls: W times the wall rows' distance
  double pressure = 0.0;  // the bonds' virial pressure, sum f r / (2 A)
  // Periodic box (NaN between walls).
  double bulk = NAN, shear_simple = NAN, shear_pure = NAN;
  double bulk_affine = NAN, shear_simple_affine = NAN, shear_pure_affine = NAN;
  // Walls, per unit length of wall (NaN in a periodic box).
  double wall_normal_stiffness = NAN, wall_shear_stiffness = NAN;
  double wall_normal_affine = NAN, wall_shear_affine = NAN;
  long long negative_modes = 0;  // negative eigenvalues of H (the factorisation's inertia)
  bool singular = false;         // a zero pivot: a floppy mode, moduli undefined
  std::string solver;            // "simplicial LDL^T" or "CHOLMOD supernodal LL^T"
  std::string note;              // why a value is 0 or NaN, or that the state is unstable
  double seconds = 0.0;          // the factorisation and the solves
};

// From a Hessian built over the state's backbone (build_hessian).
ElasticModuli elastic_moduli(const State& s, const Box& box, const Hessian& h,
                             ModuliSolver solver = ModuliSolver::Auto);
// The world's state as it is: contacts, rattlers and Hessian made here.
ElasticModuli elastic_moduli(const World& w, ModuliSolver solver = ModuliSolver::Auto);

// The Cauchy stress of the springs, tension positive: sigma_ab = -sum f r_a n_b / A
// over the contacts (A as ElasticModuli::area); at rest sigma = -P I on average.
struct Stress {
  double xx = 0.0, xy = 0.0, yy = 0.0;
};
Stress spring_stress(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n);

// The cell area the moduli and the stress use.
double moduli_area(const Box& box);

// Whether Debian's CHOLMOD was found at build time.
bool cholmod_available();

}  // namespace granular
