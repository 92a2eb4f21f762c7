// The renderer: draws a granular::Snapshot into whatever OpenGL 3.3 core context
// is current, into the framebuffer bound now. The GUI (GLFW) and the headless
// path (OSMesa, offscreen.hpp) differ only in who made the context and the GlApi.
// What is drawn is decided by build_draw_list (draw_list.hpp, no GL); this class
// only uploads and submits it.
#pragma once

#include <memory>
#include <optional>

#include "render/draw_list.hpp"
#include "render/gl_api.hpp"

namespace granular::render {

class Renderer {
 public:
  // Compiles the shaders and makes the buffers in the current context, which must
  // stay current (and alive) while the Renderer is used. Throws GraphicsError.
  explicit Renderer(const GlApi& gl);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws into the framebuffer bound now, into the width x height pixels whose
  // bottom left corner is (x, y) (a GUI's drawing region), clearing only those; the
  // cell is fitted (make_layout), or `view` replaces that fit (pan and zoom).
  void draw(const Snapshot& s, const RenderOptions& options, int width, int height,
            const std::optional<View>& view = std::nullopt, int x = 0, int y = 0);
  // The two halves of draw(), for a caller that redraws one list many times (the
  // GUI between engine frames): the list, with this renderer's font and style...
  DrawList build(const Snapshot& s, const RenderOptions& options, int width, int height,
                 const std::optional<View>& view = std::nullopt);
  // ...and its upload and drawing into the region at (x, y).
  void submit(const DrawList& list, int x = 0, int y = 0);
  // The font the glyphs of a list are drawn with, at 13 * scale pixels, for a
  // list built elsewhere (the plots, plot.hpp); a list's glyphs must come from
  // the atlas of the scale most recently asked for.
  const FontAtlas& font(int scale);
  const FrameStats& last_frame() const { return stats_; }
  const Style& style() const { return style_; }
  void set_style(const Style& style) { style_ = style; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Style style_;
  FrameStats stats_;
};

}  // namespace granular::render
