// What the binding files share: the Python-side objects (a scene, a state
// captured from a world) and the slice loop that releases the GIL and answers
// Ctrl-C.
//
// Design note. Every long call (a sweep's next row, a relaxation, n steps, the
// finder, an ensemble) runs in slices of the engine's own size (the command
// line's: at most 4096 steps and 4e6 particle-steps, about 0.1 s) with the GIL
// released; between slices it takes the GIL back and asks Python whether a
// signal came (PyErr_CheckSignals). A KeyboardInterrupt so leaves at a step
// boundary, the world whole and usable. Objects hold no Python state and the
// module none at all beyond its classes, so two worlds in two threads run at
// once.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "granular/contact.hpp"
#include "granular/measurement.hpp"
#include "granular/settings.hpp"
#include "granular/state.hpp"
#include "granular/world.hpp"

namespace granular::python {

namespace py = pybind11;

// ---- the modules' parts (module.cpp calls each once) ----
void bind_errors(py::module_& m);
void bind_scene(py::module_& m);
void bind_state(py::module_& m);
void bind_world(py::module_& m);
void bind_protocols(py::module_& m);  // run, jam, ensemble
void bind_render(py::module_& m);
void bind_moduli(py::module_& m);   // moduli, modes

// ---- a scene ----
struct PyScene {
  Settings settings;
};
// A Scene, or what Scene() takes (a preset name, a TOML path), as Settings.
Settings settings_of(const py::object& scene);

// ---- a state: one moment of a world, copied once ----
// Particle arrays are laid out as numpy wants them (N x 2 rows of x, y), so
// every array property is a read-only view of this object's memory.
struct PyState {
  using Pairs = Eigen::Array<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
  Pairs positions, velocities, forces;
  Eigen::ArrayXd radii, masses;
  std::vector<std::uint8_t> kinds;  // GrainKind
  std::vector<std::uint8_t> rattlers;  // per particle; walls never
  int n_free = 0;
  Box box;
  WorldSettings world;  // the law and step the state was made with
  World::Counters counters;
  std::vector<Contact> contacts;
  Measurement measurement;
  std::string scene_name;
  double force_floor = 0.0;  // its scene's protocol.force_floor: the load a moduli polish calls none

  // The engine's State again (a copy): for files, pictures, a new World.
  State core() const;
  World rebuild() const;  // the world in this state, forces as they were
};
// `m` is the measurement of w's state (a sweep's row), or measured here.
PyState capture(const World& w, const Measurement& m, const Settings& settings);
PyState capture(const World& w, const Settings& settings);

// ---- slices ----
// The command line's slice (run_command.cpp): ~0.1 s of engine work.
inline long long slice_steps(int particles) {
  return std::clamp<long long>(4'000'000 / std::max(1, particles), 1, 4096);
}
// Runs slice() with the GIL released until it returns true; between slices a
// pending signal raises (KeyboardInterrupt) with the work so far kept.
template <class Slice>
void run_in_slices(Slice&& slice) {
  for (;;) {
    bool done = false;
    {
      py::gil_scoped_release release;
      done = slice();
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (done) return;
  }
}

// A read-only numpy view of memory owned by `owner`.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape, std::vector<py::ssize_t> strides,
                        py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace granular::python
