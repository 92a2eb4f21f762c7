// granular.World: a scene's world for step-by-step work (steps, relaxation to
// certified rest, affine compression, the poke spring, live parameters).
//
// One Python thread at a time may use a World (a second gets RuntimeError, not
// a data race); two Worlds run in two threads at once, the GIL released.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>

#include "bindings.hpp"
#include "granular/error.hpp"
#include "granular/jamming.hpp"
#include "granular/live_parameters.hpp"
#include "granular/relaxation.hpp"
#include "granular/scene_builder.hpp"
#include "granular/stability.hpp"

namespace granular::python {
namespace {

struct PyWorld {
  Settings settings;
  StabilityInfo stability;
  std::vector<std::string> warnings;
  std::unique_ptr<World> world;
  double free_area = 0.0;
  std::mutex busy;

  double nu() const { return free_area / world->box().area(); }
};

class Using {
 public:
  explicit Using(PyWorld& w) : lock_(w.busy, std::try_to_lock) {
    if (!lock_.owns_lock()) throw std::runtime_error("this World is in use by another thread; give each thread its own");
  }

 private:
  std::unique_lock<std::mutex> lock_;
};

void warn_all(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 2) != 0) throw py::error_already_set();
}

std::unique_ptr<PyWorld> make_world(const py::object& scene, const py::object& state) {
  auto w = std::make_unique<PyWorld>();
  w->settings = settings_of(scene);
  if (state.is_none()) {
    InitialScene built = build_scene(w->settings);
    w->stability = built.stability;
    w->warnings = std::move(built.warnings);
    w->world = std::make_unique<World>(std::move(built.state), built.box, built.world);
  } else {
    // The state's own pairs set what runs stably, with the scene's law.
    w->world = std::make_unique<World>(state.cast<const PyState&>().rebuild());
    const WorldSettings& ws = w->world->settings();
    double lo = 0.0, hi = 0.0;
    reduced_mass_range(w->world->state(), lo, hi);
    w->stability = stability_info(lo, hi, ws.law.k_n, ws.law.gamma_n, ws.dt, ws.damping);
  }
  const State& s = w->world->state();
  w->free_area = std::acos(-1.0) * s.radius.head(s.n_free).square().sum();
  warn_all(w->warnings);
  return w;
}

// Experiment::set_parameter's rule: a copy of the settings, changed and checked
// as a scene file is, replaces them only when valid.
void set_parameter(PyWorld& w, const std::string& key, double value) {
  const LiveParameter* p = find_live_parameter(key);
  if (!p) {
    std::vector<std::string> known;
    for (const LiveParameter& q : live_parameters()) known.push_back(q.key);
    throw Error(ErrorKind::Scene, fmt::format("'{}' is not a live parameter; the live ones are {} (others need a new "
                                              "World: World(scene.replace(**{{'{}': ...}})))",
                                              key, fmt::join(known, ", "), key));
  }
  Settings next = w.settings;
  if (p->world && next.time.dt == 0.0) next.time.dt = w.world->settings().dt;
  p->set(next, value);
  const std::vector<std::string> problems = validate_running(next, w.stability);
  if (!problems.empty()) throw Error(ErrorKind::Scene, problems);
  w.settings = next;
  if (p->world) {
    w.world->set_law(ContactLaw{next.contact.k_n, next.contact.gamma_n, next.contact.non_attractive});
    w.world->set_dt(next.time.dt);
  }
}

void step(PyWorld& w, long long n) {
  if (n < 0) throw py::value_error(fmt::format("step({}): give a number of steps >= 0", n));
  Using in_use(w);
  long long left = n;
  run_in_slices([&] {
    for (long long k = std::min(left, slice_steps(w.world->state().size())); k > 0; --k, --left) w.world->step();
    return left == 0;
  });
}

// To certified rest (or the scene's protocol.rest) by the scene's
// protocol.relaxation, as a sweep relaxes each state; the steps it took.
long long relax(PyWorld& w, std::optional<long long> max_steps) {
  Using in_use(w);
  const ProtocolSettings& p = w.settings.protocol;
  Relaxer relaxer(p, w.stability, w.world->settings());
  const long long limit = max_steps.value_or(p.max_relax_steps);
  if (limit < relaxer.min_steps())
    throw Error(ErrorKind::Scene, fmt::format("max_steps = {} can never relax: a state is not called relaxed before the "
                                              "slowest contact's collision time, {} steps here; allow at least {}.",
                                              limit, relaxer.min_steps(), 100 * relaxer.min_steps()));
  relaxer.restart(*w.world, p);
  long long steps = 0;
  bool done = false;
  run_in_slices([&] {
    for (long long k = slice_steps(w.world->state().size()); k > 0 && !done; --k) {
      done = relaxer.step(*w.world, p, ++steps);
      if (!done && steps >= limit)
        throw Error(ErrorKind::Relaxation,
                    fmt::format("{} steps reached at nu = {:.6g} without reaching rest: {}. Allow more steps "
                                "(max_steps, protocol.max_relax_steps), loosen protocol.force_tolerance, or relax "
                                "with protocol.relaxation = \"fire\" or \"dashpot-fire\".",
                                limit, w.nu(), relaxer.residual(*w.world, p)));
    }
    return done;
  });
  return steps;
}

void compress_to(PyWorld& w, double nu) {
  if (!(std::isfinite(nu) && nu > 0.0 && nu < 1.0))
    throw py::value_error(fmt::format("compress_to({:.6g}): a packing fraction in (0, 1)", nu));
  Using in_use(w);
  compress_affinely_to(*w.world, nu, w.free_area);
}

py::list live_list(PyWorld& w) {
  py::list out;
  const LiveContext context{w.settings, w.stability, w.world->settings().dt};
  for (const LiveValue& v : live_values(context)) {
    py::dict d;
    d["key"] = v.parameter->key;
    d["label"] = v.parameter->label;
    d["unit"] = v.parameter->unit;
    d["help"] = v.parameter->help;
    d["value"] = v.value;
    d["lo"] = v.lo;
    d["hi"] = v.hi;
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_world(py::module_& m) {
  py::class_<PyWorld>(m, "World", R"(A scene's world, for step-by-step work.

    w = World("seed")          # the grains as placed, at rest
    w.compress_to(0.84)        # affine, to packing fraction 0.84
    w.relax()                  # to certified rest, as a sweep relaxes
    s = w.state                # a State (copied once)
    w["contact.gamma_n"] = 0.5 # a live parameter, checked as the GUI's slider

World(scene, state=s) continues from a State with the scene's protocol.)")
      .def(py::init(&make_world), py::arg("scene") = "seed", py::arg("state") = py::none())
      .def("step", &step, py::arg("n") = 1, "n velocity-Verlet steps (GIL released; Ctrl-C stops between slices)")
      .def("relax", &relax, py::arg("max_steps") = py::none(),
           "Relax to rest by the scene's protocol.relaxation and protocol.rest; returns the steps taken. Raises "
           "NotAtRestError past max_steps (default protocol.max_relax_steps)")
      .def("compress_to", &compress_to, py::arg("nu"),
           "Scale affinely to packing fraction nu (walls: y about the bottom row; periodic: both periods)")
      .def("poke", [](PyWorld& w, int grain, double x, double y, double stiffness, double max_force) {
        Using in_use(w);
        w.world->set_poke(Poke{grain, x, y, stiffness, max_force});
      }, py::arg("grain"), py::arg("x"), py::arg("y"), py::arg("stiffness") = 1.0,
         py::arg("max_force") = std::numeric_limits<double>::infinity(),
         "Hold free grain `grain` by a spring F = stiffness (X - x_i) to the point (x, y), |F| at most max_force; its "
         "energy is booked as work")
      .def("release", [](PyWorld& w) {
        Using in_use(w);
        w.world->set_poke(Poke{});
      }, "Let go of the poked grain")
      .def_property_readonly("poke_force", [](const PyWorld& w) { return w.world->poke_force(); })
      .def("__setitem__", [](PyWorld& w, const std::string& key, double value) {
        Using in_use(w);
        set_parameter(w, key, value);
      }, "A live parameter by its scene key, checked as the GUI's controls check it (SceneError)")
      .def("__getitem__", [](py::object self, const std::string& key) -> py::object {
        const PyWorld& w = self.cast<const PyWorld&>();
        if (const LiveParameter* p = find_live_parameter(key)) return py::float_(p->get(w.settings));
        return self.attr("scene").attr("__getitem__")(key);
      }, "A scene key's value as this world runs it")
      .def("live_parameters", &live_list, "The live parameters: key, label, unit, help, value and the range [lo, hi]")
      .def_property_readonly("state", [](PyWorld& w) {
        Using in_use(w);
        py::gil_scoped_release release;
        return capture(*w.world, w.settings);
      }, "The state now, measured (a copy)")
      .def_property_readonly("scene", [](const PyWorld& w) { return PyScene{w.settings}; })
      .def_property_readonly("nu", &PyWorld::nu, "Free grains' area over the box's packing area")
      .def_property_readonly("steps", [](const PyWorld& w) { return w.world->steps(); })
      .def_property_readonly("time", [](const PyWorld& w) { return w.world->time(); })
      .def_property_readonly("dt", [](const PyWorld& w) { return w.world->settings().dt; })
      .def_property_readonly("box", [](const PyWorld& w) { return w.world->box(); })
      .def_property_readonly("kinetic_energy", [](const PyWorld& w) { return w.world->kinetic_energy(); })
      .def_readonly("warnings", &PyWorld::warnings)
      .def("__repr__", [](const PyWorld& w) {
        return fmt::format("<granular.World '{}': {} grains, nu = {:.4f}, step {}, t = {:.6g}>", w.settings.name,
                           w.world->state().n_free, w.nu(), w.world->steps(), w.world->time());
      });
}

}  // namespace granular::python
