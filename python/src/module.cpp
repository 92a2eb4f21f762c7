// The compiled half of `import granular` (python/granular/__init__.py is the
// other): one bind_* per concept, each in its own file.
#include "bindings.hpp"

#include "granular/build_info.hpp"

PYBIND11_MODULE(_granular, m) {
  m.doc() = "granular's engine from Python: scenes, worlds, states, sweeps, the jamming finder, ensembles, moduli and modes, pictures";
  namespace gp = granular::python;
  gp::bind_errors(m);
  gp::bind_scene(m);
  gp::bind_state(m);
  gp::bind_world(m);
  gp::bind_protocols(m);
  gp::bind_render(m);
  gp::bind_moduli(m);
  m.attr("__commit__") = granular::build_commit();
}
