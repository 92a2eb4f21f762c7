#include "granular/moduli.hpp"

#include <chrono>

#include "granular/world.hpp"
#include "hessian.hpp"
#include "stiffness_solver.hpp"

namespace granular {

double moduli_area(const Box& box) {
  return box.periodic_y ? box.width * box.height : box.width * (box.y_top - box.y_bottom);
}

Stress spring_stress(const State& s, const Box& box, const std::vector<Contact>& contacts, double k_n) {
  (void)s;
  Stress st;
  for (const Contact& c : contacts) {
    const double f = k_n * c.overlap;
    st.xx -= f * c.branch_x * c.nx;
    st.xy -= f * c.branch_x * c.ny;
    st.yy -= f * c.branch_y * c.ny;
  }
  const double a = moduli_area(box);
  st.xx /= a, st.xy /= a, st.yy /= a;
  return st;
}

namespace {

// The strains' separation changes a = dr/de of one bond.
struct Strain {
  double (*ax)(const HessianBond&);
  double (*ay)(const HessianBond&);
};

// Xi (one column per strain) and the affine sums, over the bonds `use` accepts.
template <class Use>
void affine_response(const Hessian& h, const std::vector<Strain>& strains, Use&& use, Eigen::MatrixXd& xi,
                     std::vector<double>& affine) {
  xi.setZero(h.dofs(), static_cast<Eigen::Index>(strains.size()));
  affine.assign(strains.size(), 0.0);
  for (const HessianBond& b : h.bonds) {
    if (!use(b)) continue;
    for (std::size_t k = 0; k < strains.size(); ++k) {
      const double ax = strains[k].ax(b), ay = strains[k].ay(b);
      const double fx = b.kxx * ax + b.kxy * ay, fy = b.kxy * ax + b.kyy * ay;  // K a
      affine[k] += ax * fx + ay * fy;
      const auto col = static_cast<Eigen::Index>(k);
      xi(2 * b.a, col) += fx;
      xi(2 * b.a + 1, col) += fy;
      if (b.b >= 0) xi(2 * b.b, col) -= fx, xi(2 * b.b + 1, col) -= fy;
    }
  }
}

}  // namespace

ElasticModuli elastic_moduli(const State& s, const Box& box, const Hessian& h, ModuliSolver solver) {
  const auto t0 = std::chrono::steady_clock::now();
  ElasticModuli m;
  m.periodic = box.periodic_y;
  m.grains = s.n_free;
  m.backbone = static_cast<int>(h.grains.size());
  m.bonds = static_cast<long long>(h.bonds.size());
  m.area = moduli_area(box);
  double virial = 0.0;
  for (const HessianBond& b : h.bonds) virial += b.force * b.length;
  m.pressure = virial / (2.0 * m.area);

  const double a = m.area, p = m.pressure, w = box.width;
  if (m.backbone == 0) {
    m.note = "no backbone: nothing is rigid, every modulus is 0 by definition";
    if (m.periodic) m.bulk = m.shear_simple = m.shear_pure = m.bulk_affine = m.shear_simple_affine = m.shear_pure_affine = 0.0;
    else m.wall_normal_stiffness = m.wall_shear_stiffness = m.wall_normal_affine = m.wall_shear_affine = 0.0;
    return m;
  }

  std::vector<Strain> strains;
  Eigen::MatrixXd xi;
  std::vector<double> affine;
  if (m.periodic) {
    strains = {{[](const HessianBond& b) { return b.rx; }, [](const HessianBond& b) { return b.ry; }},
               {[](const HessianBond& b) { return b.ry; }, [](const HessianBond&) { return 0.0; }},
               {[](const HessianBond& b) { return b.rx; }, [](const HessianBond& b) { return -b.ry; }}};
    affine_response(h, strains, [](const HessianBond&) { return true; }, xi, affine);
  } else {
    // The top row moves down (normal) or along +x (tangential); r = x_i - x_wall.
    strains = {{[](const HessianBond&) { return 0.0; }, [](const HessianBond&) { return 1.0; }},
               {[](const HessianBond&) { return -1.0; }, [](const HessianBond&) { return 0.0; }}};
    affine_response(h, strains, [](const HessianBond& b) { return b.top_wall; }, xi, affine);
  }

  // Periodic: pin slot 0 (its two rows and columns), which takes out the translations.
  const int pinned = m.periodic ? 2 : 0;
  const int n = h.dofs() - pinned;
  std::vector<double> d2(affine);
  if (n > 0) {
    const Eigen::SparseMatrix<double> reduced = h.matrix.bottomRightCorner(n, n);
    const StiffnessSolution sol = solve_stiffness(reduced, xi.bottomRows(n), solver);
    m.solver = sol.solver;
    m.negative_modes = sol.negative_pivots;
    m.singular = sol.singular;
    for (std::size_t k = 0; k < d2.size(); ++k)
      d2[k] -= xi.col(static_cast<Eigen::Index>(k)).bottomRows(n).dot(sol.x.col(static_cast<Eigen::Index>(k)));
  }
  if (m.singular) {
    m.note = "the Hessian has a floppy mode beyond the trivial ones (a zero pivot): the moduli are undefined";
    for (double& v : d2) v = NAN;
  } else if (m.negative_modes > 0) {
    m.note = "unstable: the Hessian has " + std::to_string(m.negative_modes) +
             " negative eigenvalue(s), the state is a saddle, not a minimum";
  }
  if (m.periodic) {
    m.bulk = (d2[0] + 2.0 * a * p) / (4.0 * a);
    m.shear_simple = d2[1] / a;
    m.shear_pure = d2[2] / (4.0 * a) - 0.5 * p;
    m.bulk_affine = (affine[0] + 2.0 * a * p) / (4.0 * a);
    m.shear_simple_affine = affine[1] / a;
    m.shear_pure_affine = affine[2] / (4.0 * a) - 0.5 * p;
  } else {
    m.wall_normal_stiffness = d2[0] / w;
    m.wall_shear_stiffness = d2[1] / w;
    m.wall_normal_affine = affine[0] / w;
    m.wall_shear_affine = affine[1] / w;
  }
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return m;
}

ElasticModuli elastic_moduli(const World& w, ModuliSolver solver) {
  const std::vector<Contact> contacts = w.contacts();
  const Rattlers r = find_rattlers(w.state(), contacts);
  const Hessian h = build_hessian(w.state(), contacts, r, w.settings().law.k_n);
  return elastic_moduli(w.state(), w.box(), h, solver);
}

}  // namespace granular
