// render(): a State drawn by the one renderer (app/render) in an OSMesa
// context, as `granular render` draws it: a PNG, or an H x W x 4 uint8 image.
//
// Making the context costs about 0.15 s (llvmpipe compiles the shaders), so a
// Renderer keeps one for many pictures; render() makes one per call.
#include <fmt/format.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "bindings.hpp"
#include "granular/error.hpp"
#include "granular/rest.hpp"
#include "granular/snapshot.hpp"
#include "render/headless.hpp"
#include "render/png_io.hpp"

namespace granular::python {
namespace {

struct View {
  std::string color_by = "force", colormap = "viridis", force_scale = "auto", title, note;
  bool text = true, colour_bar = true, dim_rattlers = false;
};

render::RenderOptions options_of(const View& v, const PyState& s) {
  static const std::map<std::string, render::ColorBy> by = {
      {"none", render::ColorBy::None},         {"contacts", render::ColorBy::Contacts},
      {"rattlers", render::ColorBy::Rattlers}, {"force", render::ColorBy::Force},
      {"photoelastic", render::ColorBy::Photoelastic}};
  render::RenderOptions o;
  const auto it = by.find(v.color_by);
  if (it == by.end())
    throw py::value_error(fmt::format("color_by='{}': one of none, contacts, rattlers, force, photoelastic", v.color_by));
  o.color_by = it->second;
  try {
    o.force_scale = render::ForceScale::parse(v.force_scale);
    render::colormap(v.colormap);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  o.colormap = v.colormap;
  o.text = v.text;
  o.colour_bar = v.colour_bar;
  o.dim_rattlers = v.dim_rattlers;
  o.title = v.title.empty() ? s.scene_name : v.title;
  o.note = v.note.empty() ? rest_summary(s.measurement) : v.note;
  return o;
}

class PyRenderer {
 public:
  PyRenderer(int width, int height) {
    if (width <= 0 || height <= 0)
      throw py::value_error(fmt::format("a picture of {} x {} pixels: give at least 1 on each side", width, height));
    py::gil_scoped_release release;
    headless_ = std::make_unique<render::Headless>(width, height);
    headless_->release();  // draw() makes it current in whichever thread draws
  }

  py::object draw(const PyState& s, const py::object& path, const View& view) {
    const render::RenderOptions o = options_of(view, s);
    const std::string file = path.is_none() ? "" : py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
    render::Image image;
    {
      py::gil_scoped_release release;
      std::lock_guard<std::mutex> lock(busy_);
      headless_->make_current();  // a context is current in one thread at a time
      SnapshotOptions so;
      so.rattlers = true;
      image = headless_->render(make_snapshot(s.rebuild(), so), o);
      headless_->release();
      if (!file.empty()) render::write_png(file, image);
    }
    if (!file.empty()) return py::none();
    py::array_t<std::uint8_t> rgba({image.height, image.width, 4});
    auto out = rgba.mutable_unchecked<3>();
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const std::uint8_t* p = image.pixel(x, y);
        out(y, x, 0) = p[0], out(y, x, 1) = p[1], out(y, x, 2) = p[2], out(y, x, 3) = 255;
      }
    return rgba;
  }

  int width() const { return headless_->width(); }
  int height() const { return headless_->height(); }

 private:
  std::unique_ptr<render::Headless> headless_;
  std::mutex busy_;
};

View view_of(const py::kwargs& kw) {
  View v;
  for (const auto& [k, value] : kw) {
    const std::string key = py::str(k);
    if (key == "color_by") v.color_by = value.cast<std::string>();
    else if (key == "colormap") v.colormap = value.cast<std::string>();
    else if (key == "force_scale") v.force_scale = py::str(value).cast<std::string>();
    else if (key == "title") v.title = value.cast<std::string>();
    else if (key == "note") v.note = value.cast<std::string>();
    else if (key == "text") v.text = value.cast<bool>();
    else if (key == "colour_bar" || key == "color_bar") v.colour_bar = value.cast<bool>();
    else if (key == "dim_rattlers") v.dim_rattlers = value.cast<bool>();
    else
      throw py::type_error(fmt::format("render(): unknown option '{}'; the options are color_by, colormap, force_scale, "
                                       "title, note, text, colour_bar, dim_rattlers",
                                       key));
  }
  return v;
}

}  // namespace

void bind_render(py::module_& m) {
  py::class_<PyRenderer>(m, "Renderer", "An OSMesa context and the renderer, kept for many pictures of one size.")
      .def(py::init<int, int>(), py::arg("width") = 800, py::arg("height") = 800)
      .def("render", [](PyRenderer& r, const PyState& s, const py::object& path, const py::kwargs& kw) {
        return r.draw(s, path, view_of(kw));
      }, py::arg("state"), py::arg("path") = py::none(), "As granular.render(), in this renderer's size")
      .def_property_readonly("width", &PyRenderer::width)
      .def_property_readonly("height", &PyRenderer::height)
      .def("__repr__", [](const PyRenderer& r) { return fmt::format("<granular.Renderer {} x {} (OSMesa)>", r.width(), r.height()); });
  m.def("render", [](const PyState& s, const py::object& path, int width, int height, const py::kwargs& kw) {
    PyRenderer r(width, height);
    return r.draw(s, path, view_of(kw));
  }, py::arg("state"), py::arg("path") = py::none(), py::kw_only(), py::arg("width") = 800, py::arg("height") = 800,
     R"(Draw a State as `granular render` does: to a PNG at `path` (returns None), or, with no path, an
H x W x 4 uint8 RGBA image. Options: color_by (none, contacts, rattlers, force, photoelastic),
colormap, force_scale ("auto", "p95" or a force), title, note, text, colour_bar, dim_rattlers.
Raises GraphicsError without OSMesa / OpenGL 3.3.)");
}

}  // namespace granular::python
