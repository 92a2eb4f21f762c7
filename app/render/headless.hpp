// Pictures without a display: an OSMesa context, an offscreen framebuffer of the
// picture's size and the one Renderer, together. The render command, the tests
// and the benchmark use this; the GUI builds a Renderer on its GLFW context.
#pragma once

#include <memory>

#include "render/offscreen.hpp"
#include "render/osmesa_context.hpp"
#include "render/renderer.hpp"

namespace granular::render {

class Headless {
 public:
  // Throws GraphicsError (no OSMesa, GL older than 3.3, a size GL cannot draw).
  Headless(int width, int height);

  Image render(const Snapshot& s, const RenderOptions& options);
  // A list built elsewhere (a plot), of this target's size.
  Image render(const DrawList& list);
  // Draws without reading back (the benchmark's frame), finished with glFinish.
  void draw(const Snapshot& s, const RenderOptions& options);

  const GlApi& gl() const { return context_.gl(); }
  // Hands the context from one thread to another (OsMesaContext).
  void make_current() { context_.make_current(); }
  void release() { context_.release(); }
  Renderer& renderer() { return *renderer_; }
  int width() const { return target_->width(); }
  int height() const { return target_->height(); }

 private:
  OsMesaContext context_;
  std::unique_ptr<OffscreenTarget> target_;
  std::unique_ptr<Renderer> renderer_;
};

}  // namespace granular::render
