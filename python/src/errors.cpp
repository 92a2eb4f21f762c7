// granular.Error and one subclass per exit-code class of the command line
// (app/cli/exit_codes.hpp): the engine's granular::Error by its kind, the
// renderer's GraphicsError as 7. Each class carries the CLI's exit_code.
#include "bindings.hpp"

#include "granular/ensemble.hpp"
#include "granular/error.hpp"
#include "render/render_error.hpp"

namespace granular::python {
namespace {

struct ErrorClasses {
  PyObject *base = nullptr, *scene = nullptr, *input = nullptr, *output = nullptr, *divergence = nullptr,
           *relaxation = nullptr, *graphics = nullptr;
};
// Made once at import and never changed: the module's only shared data.
ErrorClasses classes;

PyObject* make_class(py::module_& m, const char* name, PyObject* bases, int exit_code, const char* doc) {
  const std::string qualified = std::string("granular.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!type) throw py::error_already_set();
  if (exit_code > 0) PyObject_SetAttrString(type, "exit_code", py::int_(exit_code).ptr());
  m.add_object(name, py::handle(type));
  return type;
}

PyObject* class_of(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::Scene: return classes.scene;
    case ErrorKind::Input: return classes.input;
    case ErrorKind::Output: return classes.output;
    case ErrorKind::Divergence: return classes.divergence;
    case ErrorKind::Relaxation: return classes.relaxation;
  }
  return classes.base;
}

}  // namespace

void bind_errors(py::module_& m) {
  classes.base = make_class(m, "Error", PyExc_Exception, 0,
                            "Base of every error granular reports; exit_code is the command line's for the same.");
  auto bases = [](PyObject* also) { return py::make_tuple(py::handle(classes.base), py::handle(also)); };
  // A bad scene is a bad value: it is a ValueError too.
  classes.scene = make_class(m, "SceneError", bases(PyExc_ValueError).ptr(), static_cast<int>(ErrorKind::Scene),
                             "Invalid scene: unknown key, wrong type, value out of range, impossible geometry or an "
                             "unstable time step (exit code 2).");
  classes.input = make_class(m, "InputError", classes.base, static_cast<int>(ErrorKind::Input),
                             "An unreadable, truncated or corrupt input file: scene, configuration, checkpoint "
                             "(exit code 3).");
  classes.output = make_class(m, "OutputError", classes.base, static_cast<int>(ErrorKind::Output),
                              "An output file that cannot be written (exit code 4).");
  classes.divergence = make_class(m, "DivergenceError", classes.base, static_cast<int>(ErrorKind::Divergence),
                                  "The run diverged: NaN, runaway energy, a grain through a wall (exit code 5).");
  classes.relaxation = make_class(m, "NotAtRestError", classes.base, static_cast<int>(ErrorKind::Relaxation),
                                  "A relaxation did not reach rest within protocol.max_relax_steps (exit code 6).");
  classes.graphics = make_class(m, "GraphicsError", classes.base, 7,
                                "No OSMesa or OpenGL 3.3 for render(), or a picture size it cannot draw "
                                "(exit code 7).");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(class_of(e.kind()), e.what());
    } catch (const render::GraphicsError& e) {
      PyErr_SetString(classes.graphics, e.what());
    }
  });
}

}  // namespace granular::python
