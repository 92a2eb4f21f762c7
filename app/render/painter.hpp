// Pixel-space pieces of a draw list: filled rectangles into a quad vector, text
// as glyph quads, and (for the plots) strokes. Shared by the snapshot's overlay
// (draw_list.cpp) and the plots (plot.cpp).
#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include "render/draw_list.hpp"
#include "render/font.hpp"

namespace granular::render {

inline void put_rgba(std::uint8_t* out, Rgb8 c, std::uint8_t a = 255) {
  out[0] = c.r;
  out[1] = c.g;
  out[2] = c.b;
  out[3] = a;
}

struct Painter {
  DrawList& list;
  const FontAtlas& font;
  void rect(std::vector<QuadInstance>& into, double x0, double y0, double x1, double y1, Rgb8 c,
            std::uint8_t a = 255) {
    QuadInstance q{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                   0, 0, 0, 0, {}};
    put_rgba(q.rgba, c, a);
    into.push_back(q);
  }
  void rect(double x0, double y0, double x1, double y1, Rgb8 c, std::uint8_t a = 255) {
    rect(list.overlay, x0, y0, x1, y1, c, a);
  }
  // A line from (x0, y0) to (x1, y1), pixels, `half_width` pixels either side.
  void stroke(double x0, double y0, double x1, double y1, double half_width, Rgb8 c) {
    QuadInstance q{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                   static_cast<float>(half_width), 0, 0, 0, {}};
    put_rgba(q.rgba, c);
    list.strokes.push_back(q);
  }
  // Text with its line's top at `top` (pixels, y up); returns the pen's end.
  double text(std::string_view utf8, double x, double top, Rgb8 c) {
    double pen = std::round(x);
    top = std::round(top);
    for (char32_t ch : decode_utf8(utf8)) {
      const Glyph g = font.glyph(ch);
      if (g.visible) {
        QuadInstance q{static_cast<float>(pen + g.x0), static_cast<float>(top - g.y1),
                       static_cast<float>(pen + g.x1), static_cast<float>(top - g.y0),
                       g.u0, g.v1, g.u1, g.v0, {}};
        put_rgba(q.rgba, c);
        list.glyphs.push_back(q);
      }
      pen += g.advance;
    }
    return pen;
  }
};

}  // namespace granular::render
