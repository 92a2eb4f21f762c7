// granular.State: one moment of a world, copied once when it is captured; its
// arrays are then read-only views of that copy, and its numbers are the
// results CSV's row, by the CSV's column names (measurement_fields()).
#include <fmt/format.h>

#include "bindings.hpp"
#include "granular/configuration.hpp"
#include "granular/observables.hpp"
#include "granular/rattlers.hpp"
#include "granular/relaxation.hpp"
#include "granular/results_csv.hpp"
#include "granular/scene_builder.hpp"
#include "granular/scene_file.hpp"
#include "granular/world.hpp"

namespace granular::python {

State PyState::core() const {
  State s;
  const int n = static_cast<int>(radii.size());
  s.resize(n);
  s.x = positions.col(0);
  s.y = positions.col(1);
  s.vx = velocities.col(0);
  s.vy = velocities.col(1);
  s.fx = forces.col(0);
  s.fy = forces.col(1);
  s.radius = radii;
  s.mass = masses;
  for (int i = 0; i < n; ++i) {
    s.kind[i] = static_cast<GrainKind>(kinds[i]);
    s.inv_mass[i] = s.kind[i] == GrainKind::Free ? 1.0 / masses[i] : 0.0;
  }
  s.n_free = n_free;
  return s;
}

World PyState::rebuild() const { return World(core(), box, world, counters); }

PyState capture(const World& w, const Measurement& m, const Settings& settings) {
  PyState p;
  const State& s = w.state();
  const int n = s.size();
  p.positions.resize(n, 2);
  p.velocities.resize(n, 2);
  p.forces.resize(n, 2);
  p.positions.col(0) = s.x;
  p.positions.col(1) = s.y;
  p.velocities.col(0) = s.vx;
  p.velocities.col(1) = s.vy;
  p.forces.col(0) = s.fx;
  p.forces.col(1) = s.fy;
  p.radii = s.radius;
  p.masses = s.mass;
  p.kinds.resize(n);
  for (int i = 0; i < n; ++i) p.kinds[i] = static_cast<std::uint8_t>(s.kind[i]);
  p.n_free = s.n_free;
  p.box = w.box();
  p.world = w.settings();
  p.counters = w.counters();
  p.contacts = w.contacts();
  const Rattlers r = find_rattlers(s, p.contacts);
  p.rattlers.assign(n, 0);
  for (int i = 0; i < s.n_free; ++i) p.rattlers[i] = r.is_rattler[i] ? 1 : 0;
  p.measurement = m;
  p.scene_name = settings.name;
  p.force_floor = settings.protocol.force_floor;
  return p;
}

PyState capture(const World& w, const Settings& settings) {
  Measurement m = measure(w, settings.box.bulk_margin, rest_tolerance(settings.protocol));
  m.step = w.steps();
  return capture(w, m, settings);
}

namespace {

py::object field_value(const MeasurementField& f, const Measurement& m) {
  if (f.kind == MeasurementField::Kind::Integer) return py::int_(m.*f.integer);
  return py::float_(f.get(m));
}

const MeasurementField* find_field(const std::string& name) {
  for (const MeasurementField& f : measurement_fields())
    if (name == f.name) return &f;
  return nullptr;
}

// A particle array of N x 2 doubles, a row per particle.
py::array pairs(const PyState::Pairs& a, py::handle owner) {
  const auto n = static_cast<py::ssize_t>(a.rows());
  return readonly_view(a.data(), {n, 2}, {2 * static_cast<py::ssize_t>(sizeof(double)), sizeof(double)}, owner);
}

py::array column(const Eigen::ArrayXd& a, py::handle owner) {
  return readonly_view(a.data(), {static_cast<py::ssize_t>(a.size())}, {sizeof(double)}, owner);
}

// Views into the contact list's structs: strided, no copy.
template <class T>
py::array contact_view(const PyState& p, const T Contact::*first, py::ssize_t width, py::handle owner) {
  static const Contact probe{};
  const py::ssize_t m = static_cast<py::ssize_t>(p.contacts.size());
  const auto stride = static_cast<py::ssize_t>(sizeof(Contact));
  const auto offset = reinterpret_cast<const char*>(&(probe.*first)) - reinterpret_cast<const char*>(&probe);
  const T* data = p.contacts.empty() ? nullptr
                                     : reinterpret_cast<const T*>(reinterpret_cast<const char*>(p.contacts.data()) + offset);
  if (p.contacts.empty()) {
    static const T none[2] = {};
    data = none;
  }
  if (width == 1) return readonly_view(data, {m}, {stride}, owner);
  return readonly_view(data, {m, width}, {stride, static_cast<py::ssize_t>(sizeof(T))}, owner);
}

std::string describe(const PyState& p) {
  const Measurement& m = p.measurement;
  return fmt::format("<granular.State '{}' at step {}: {} grains{}, nu = {:.4f}, Z = {:.3f}, Z_rattler_free = {:.3f}, "
                     "P_virial = {:.3g}, {}>",
                     p.scene_name, m.step, p.n_free,
                     p.radii.size() > p.n_free ? fmt::format(" and {} wall particles", p.radii.size() - p.n_free) : "",
                     m.nu, m.z, m.z_rattler_free, m.pressure_virial, m.at_rest ? "at rest" : "not at rest");
}

}  // namespace

void bind_state(py::module_& m) {
  py::class_<Box>(m, "Box", "The simulation cell (read-only).")
      .def_readonly("periodic", &Box::periodic_y, "Periodic in y too (else rough walls at y_bottom and y_top)")
      .def_readonly("width", &Box::width)
      .def_readonly("height", &Box::height, "Periodic box only")
      .def_readonly("y_bottom", &Box::y_bottom, "Walls only: centre line of the bottom row")
      .def_readonly("y_top", &Box::y_top, "Walls only: centre line of the top row")
      .def_readonly("wall_radius", &Box::wall_radius)
      .def_property_readonly("packing_height", &Box::packing_height, "The height nu is measured in")
      .def_property_readonly("area", &Box::area)
      .def("__repr__", [](const Box& b) {
        return b.periodic_y ? fmt::format("<granular.Box periodic {:.6g} x {:.6g}>", b.width, b.height)
                            : fmt::format("<granular.Box walls {:.6g} wide, rows at y = {:.6g} and {:.6g}>", b.width,
                                          b.y_bottom, b.y_top);
      });

  auto cls = py::class_<PyState>(m, "State", R"(One moment of a world: particle arrays and the results CSV's numbers.

Particles are free grains first, then wall particles (kinds: 0 free, 1 bottom
row, 2 top row). Every array is a read-only numpy view of this object's memory
(no copy); the copy is made once, when the state is captured. Every CSV column
is state["name"]; those that do not clash with an array are attributes too
(state.Z_rattler_free; the counts "contacts" and "rattlers" only as items).)");
  cls.def_property_readonly("positions", [](py::object self) { return pairs(self.cast<const PyState&>().positions, self); },
                            "N x 2 centres (float64 view)")
      .def_property_readonly("velocities", [](py::object self) { return pairs(self.cast<const PyState&>().velocities, self); })
      .def_property_readonly("forces", [](py::object self) { return pairs(self.cast<const PyState&>().forces, self); },
                             "N x 2 total contact forces at this moment")
      .def_property_readonly("radii", [](py::object self) { return column(self.cast<const PyState&>().radii, self); })
      .def_property_readonly("masses", [](py::object self) { return column(self.cast<const PyState&>().masses, self); })
      .def_property_readonly("kinds", [](py::object self) {
        const auto& p = self.cast<const PyState&>();
        return readonly_view(p.kinds.data(), {static_cast<py::ssize_t>(p.kinds.size())}, {1}, self);
      }, "uint8 per particle: 0 free, 1 bottom wall, 2 top wall")
      .def_property_readonly("rattlers", [](py::object self) {
        const auto& p = self.cast<const PyState&>();
        return readonly_view(reinterpret_cast<const bool*>(p.rattlers.data()), {static_cast<py::ssize_t>(p.rattlers.size())},
                             {1}, self);
      }, "bool per particle: a free grain with fewer than 3 contacts once rattlers are removed repeatedly")
      .def_property_readonly("contacts", [](py::object self) {
        return contact_view(self.cast<const PyState&>(), &Contact::i, 2, self);
      }, "M x 2 int32 particle indices (i free, i < j); a strided view")
      .def_property_readonly("contact_forces", [](py::object self) {
        return contact_view(self.cast<const PyState&>(), &Contact::force, 1, self);
      }, "M normal force magnitudes (docs/physics.md, The contact force), along the normal")
      .def_property_readonly("overlaps", [](py::object self) {
        return contact_view(self.cast<const PyState&>(), &Contact::overlap, 1, self);
      })
      .def_property_readonly("normals", [](py::object self) {
        return contact_view(self.cast<const PyState&>(), &Contact::nx, 2, self);
      }, "M x 2 unit normals (x_i - x_j) / r_ij, minimum image")
      .def_property_readonly("branch_vectors", [](py::object self) {
        return contact_view(self.cast<const PyState&>(), &Contact::branch_x, 2, self);
      }, "M x 2 x_i - x_j, minimum image")
      .def_readonly("n_free", &PyState::n_free)
      .def_property_readonly("box", [](const PyState& p) { return p.box; })
      .def_readonly("scene_name", &PyState::scene_name)
      .def_property_readonly("dt", [](const PyState& p) { return p.world.dt; })
      .def_property_readonly("measurement", [](const PyState& p) {
        py::dict d;
        for (const MeasurementField& f : measurement_fields()) d[f.name] = field_value(f, p.measurement);
        return d;
      }, "Every CSV column by name")
      .def("__getitem__", [](const PyState& p, const std::string& name) {
        const MeasurementField* f = find_field(name);
        if (!f) throw py::key_error(fmt::format("'{}' is not a column of the results CSV ({})", name, results_header()));
        return field_value(*f, p.measurement);
      })
      .def("csv_row", [](const PyState& p) { return results_row(p.measurement); },
           "This state's row of the results CSV, as `granular run` writes it")
      .def("to_configuration", [](const PyState& p, const py::object& path) {
        const std::string file = py::str(py::module_::import("os").attr("fspath")(path));
        write_configuration(file, p.core());
      }, py::arg("path"), "Write the configuration CSV (grains.initial_configuration reads it back to the bit)")
      .def_static("from_configuration", [](const py::object& path, const py::object& scene) {
        Settings s = settings_of(scene);
        s.grains.initial_configuration = py::str(py::module_::import("os").attr("fspath")(path));
        InitialScene built = build_scene(s);
        const World w(std::move(built.state), built.box, built.world);
        return capture(w, s);
      }, py::arg("path"), py::arg("scene") = "seed",
      "The state of `scene` with grains.initial_configuration = path, at rest as read (a periodic box takes its "
      "height from grains.placement_packing, as `granular run` does)")
      .def("__repr__", &describe);
  for (const MeasurementField& f : measurement_fields()) {
    const std::string name = f.name;
    if (name == "contacts" || name == "rattlers") continue;  // the arrays; state["contacts"] is the count
    cls.def_property_readonly(name.c_str(), [f](const PyState& p) { return field_value(f, p.measurement); });
  }
  m.def("results_header", &results_header, "The results CSV's header line, the column names (no newline)");
}

}  // namespace granular::python
