// granular.Scene: what the command line means by SCENE with its --set and --seed
// (load_scene_or_preset), so the same scene gives the same messages.
#include <fmt/format.h>

#include <limits>

#include "bindings.hpp"
#include "granular/error.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"

namespace granular::python {
namespace {

// A TOML basic string.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) out += fmt::format("\\u{:04X}", static_cast<int>(c));
    else out += c;
  }
  return out + "\"";
}

// A keyword's value as the TOML text --set would carry: floats in their shortest
// form that reads back to the same bits (Python's repr).
std::string toml_value(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return toml_string(v.cast<std::string>());
  if (PyFloat_Check(v.ptr())) return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  if (PyIndex_Check(v.ptr())) return py::str(py::int_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  if (py::hasattr(v, "__fspath__")) return toml_string(py::str(py::module_::import("os").attr("fspath")(v)));
  if (py::hasattr(v, "__float__"))  // numpy scalars and the like
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  throw py::type_error(fmt::format("{} = {}: a scene value is a number, a bool or a string", key,
                                   py::repr(v).cast<std::string>()));
}

// --seed as the command line checks it, then as resolve_scene passes it on
// (app/cli/front_door.cpp): above the TOML integer range, a decimal string.
std::string seed_override(const py::handle& v) {
  const std::string text = py::str(v).cast<std::string>();
  bool ok = PyIndex_Check(v.ptr()) && !py::isinstance<py::bool_>(v);
  unsigned long long seed = 0;
  if (ok) {
    seed = PyLong_AsUnsignedLongLong(py::int_(py::reinterpret_borrow<py::object>(v)).ptr());
    if (PyErr_Occurred()) PyErr_Clear(), ok = false;
  }
  if (!ok) throw Error(ErrorKind::Scene, "'" + text + "' is not a seed: use a whole number from 0 to 18446744073709551615");
  const bool fits = seed <= static_cast<unsigned long long>(std::numeric_limits<long long>::max());
  return "grains.radii.seed=" + (fits ? std::to_string(seed) : "\"" + std::to_string(seed) + "\"");
}

std::vector<std::string> overrides_of(const py::kwargs& kw) {
  std::vector<std::string> sets;
  for (const auto& [k, v] : kw) {
    const std::string key = py::str(k).cast<std::string>();
    if (key == "seed") sets.push_back(seed_override(v));
    else sets.push_back(key + "=" + toml_value(key, v));
  }
  return sets;
}

std::string describe(const Settings& s) {
  const bool periodic = s.box.boundary == Boundary::Periodic;
  const std::string grains = s.grains.initial_configuration.empty() ? fmt::format("{} grains", s.grains.count)
                                                                    : "grains from " + s.grains.initial_configuration;
  return fmt::format("<granular.Scene '{}': {}, {} box {:g} wide, nu {:g} -> {:g} by {:g}, seed {}>", s.name, grains,
                     periodic ? "periodic" : "walled", s.box.width, s.protocol.nu_start, s.protocol.nu_end,
                     s.protocol.step, s.grains.radii.seed);
}

}  // namespace

Settings settings_of(const py::object& scene) {
  if (py::isinstance<PyScene>(scene)) return scene.cast<const PyScene&>().settings;
  return py::module_::import("granular").attr("Scene")(scene).cast<const PyScene&>().settings;
}

void bind_scene(py::module_& m) {
  py::class_<PyScene>(m, "Scene", R"(A scene: a preset's name or a TOML file, with keyword overrides.

    Scene("periodic", seed=3, **{"protocol.nu_end": 0.86})

Keys are the scene file's dotted keys (Scene.keys()); values are checked as
`granular run SCENE --set KEY=VALUE` checks them, every problem in one
SceneError. A name that is neither a file nor a preset is an InputError.)")
      .def(py::init([](const py::object& scene, const py::kwargs& kw) {
             std::string name;
             if (py::hasattr(scene, "__fspath__")) name = py::str(py::module_::import("os").attr("fspath")(scene));
             else name = scene.cast<std::string>();
             return PyScene{load_scene_or_preset(name, overrides_of(kw))};
           }),
           py::arg("scene") = "seed")
      .def_static(
          "from_toml",
          [](const std::string& text, const std::string& source, const py::kwargs& kw) {
            return PyScene{parse_scene(text, source, overrides_of(kw))};
          },
          py::arg("text"), py::arg("source") = "<string>", "A scene from TOML text (keyword overrides as Scene()).")
      .def(
          "replace",
          [](const PyScene& s, const py::kwargs& kw) {
            return PyScene{parse_scene(scene_to_toml(s.settings), s.settings.name, overrides_of(kw))};
          },
          "A copy with these keys changed (and seed=), checked as Scene() checks them.")
      .def("to_toml", [](const PyScene& s) { return scene_to_toml(s.settings); },
           "The scene as a TOML file reads it back (floats to the bit).")
      .def_static("keys", &scene_keys, "Every key a scene may set, dotted, in file order.")
      .def_static("presets", &preset_names, "The names of the compiled-in scenes.")
      .def_property_readonly("name", [](const PyScene& s) { return s.settings.name; })
      .def_property_readonly("grains", [](const PyScene& s) { return s.settings.grains.count; })
      .def_property_readonly("seed", [](const PyScene& s) { return s.settings.grains.radii.seed; })
      .def_property_readonly("periodic", [](const PyScene& s) { return s.settings.box.boundary == Boundary::Periodic; })
      .def("__eq__", [](const PyScene& a, const PyScene& b) { return scene_to_toml(a.settings) == scene_to_toml(b.settings); })
      .def("__repr__", [](const PyScene& s) { return describe(s.settings); })
      .def(py::pickle([](const PyScene& s) { return scene_to_toml(s.settings); },
                      [](const std::string& text) { return PyScene{parse_scene(text, "<pickle>")}; }));
}

}  // namespace granular::python
