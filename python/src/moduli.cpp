// moduli() and modes(): a State's elastic moduli by linear response and its
// vibrational modes (engine/include/analysis/granular/moduli.hpp, spectrum.hpp), made
// from the State's own copy of the configuration.
#include <fmt/format.h>

#include <optional>

#include "bindings.hpp"
#include "granular/mechanics.hpp"
#include "granular/moduli.hpp"
#include "granular/spectrum.hpp"

namespace granular::python {
namespace {

ModuliSolver solver_of(const std::string& name) {
  if (name == "auto") return ModuliSolver::Auto;
  if (name == "simplicial") return ModuliSolver::Simplicial;
  if (name == "cholmod") return ModuliSolver::Cholmod;
  throw py::value_error(fmt::format("solver='{}': one of auto, simplicial, cholmod", name));
}

py::dict moduli(const PyState& p, const std::string& solver_name, double rest_tolerance) {
  MechanicsOptions o;
  o.solver = solver_of(solver_name);
  o.rest_tolerance = rest_tolerance;
  o.force_floor = p.force_floor;  // as granular moduli takes the scene's
  o.modes = 0;
  Mechanics mech;
  {
    py::gil_scoped_release release;
    mech = measure_mechanics(p.rebuild(), o);  // polished on first, as granular moduli does
  }
  const ElasticModuli& e = mech.moduli;
  py::dict d;
  d["periodic"] = e.periodic;
  d["grains"] = e.grains;
  d["backbone"] = e.backbone;
  d["bonds"] = e.bonds;
  d["area"] = e.area;
  d["pressure"] = e.pressure;
  d["bulk"] = e.bulk;
  d["shear_simple"] = e.shear_simple;
  d["shear_pure"] = e.shear_pure;
  d["bulk_affine"] = e.bulk_affine;
  d["shear_simple_affine"] = e.shear_simple_affine;
  d["shear_pure_affine"] = e.shear_pure_affine;
  d["wall_normal_stiffness"] = e.wall_normal_stiffness;
  d["wall_shear_stiffness"] = e.wall_shear_stiffness;
  d["wall_normal_affine"] = e.wall_normal_affine;
  d["wall_shear_affine"] = e.wall_shear_affine;
  d["negative_modes"] = e.negative_modes;
  d["singular"] = e.singular;
  d["solver"] = e.solver;
  d["note"] = e.note;
  d["seconds"] = e.seconds;
  d["polish_steps"] = mech.polish_steps;
  d["force_balance_max"] = mech.force_balance;
  d["Z_rattler_free"] = mech.z_rattler_free;
  d["isostatic_excess"] = mech.isostatic_excess;
  return d;
}

py::dict modes(const PyState& p, std::optional<int> count, bool vectors) {
  Spectrum sp;
  {
    py::gil_scoped_release release;
    sp = state_modes(p.core(), p.box, p.contacts, p.world.law.k_n, count, vectors);
  }
  py::dict d;
  d["grains"] = py::array_t<int>(static_cast<py::ssize_t>(sp.grains.size()), sp.grains.data());
  d["omega2"] = py::array_t<double>(static_cast<py::ssize_t>(sp.eigenvalues.size()), sp.eigenvalues.data());
  py::array_t<double> omega(static_cast<py::ssize_t>(sp.eigenvalues.size()));
  for (std::size_t k = 0; k < sp.eigenvalues.size(); ++k) omega.mutable_at(k) = sp.omega(k);
  d["omega"] = omega;
  d["participation"] = py::array_t<double>(static_cast<py::ssize_t>(sp.participation.size()), sp.participation.data());
  if (vectors) {  // 2 N' x modes, column-major as Eigen holds it: copied into a C-ordered array
    py::array_t<double> v({static_cast<py::ssize_t>(sp.displacements.rows()), static_cast<py::ssize_t>(sp.displacements.cols())});
    auto out = v.mutable_unchecked<2>();
    for (Eigen::Index r = 0; r < sp.displacements.rows(); ++r)
      for (Eigen::Index c = 0; c < sp.displacements.cols(); ++c) out(r, c) = sp.displacements(r, c);
    d["displacements"] = v;
  }
  d["negative_modes"] = sp.negative_modes;
  d["trivial_removed"] = sp.trivial_removed;
  d["full"] = sp.full;
  d["method"] = sp.method;
  d["seconds"] = sp.seconds;
  const DensityOfStates dos = density_of_states(sp);
  d["omega_star"] = omega_star(dos);
  return d;
}

}  // namespace

void bind_moduli(py::module_& m) {
  m.def("moduli", &moduli, py::arg("state"), py::kw_only(), py::arg("solver") = "auto",
        py::arg("rest_tolerance") = MechanicsOptions{}.rest_tolerance,
        "Elastic moduli of a state at rest by linear response with the non-affine correction, measured (as granular "
        "moduli does) on a copy relaxed on by FIRE to a force balance of rest_tolerance (0: as it is), the state's "
        "scene's protocol.force_floor the least load: periodic B, "
        "G_simple, G_pure (and their affine parts), between walls the wall's normal and tangential stiffness per "
        "unit length; negative_modes, singular and a note say when a value is 0, NaN or from an unstable state");
  m.def("modes", &modes, py::arg("state"), py::kw_only(), py::arg("count") = py::none(), py::arg("vectors") = false,
        "Vibrational modes of the mass-weighted dynamical matrix over the backbone: the lowest `count` (shift-invert "
        "Lanczos), or all (count=None, dense, up to 4000 backbone grains); omega2 ascending with the trivial modes "
        "removed, omega, participation, the displacements (2 N' x modes) with vectors=True, omega_star");
}

}  // namespace granular::python
