#include "render/plot_draw_list.hpp"

#include <numbers>

#include "render/painter.hpp"

namespace granular::render {
namespace {

class DrawListPainter final : public PlotPainter {
 public:
  DrawListPainter(DrawList& list, const FontAtlas& font) : paint_{list, font}, height_(list.height) {}
  void rect(const PlotRect& r) override {
    paint_.rect(r.box.x, height_ - r.box.bottom(), r.box.right(), height_ - r.box.y, r.colour);
  }
  void polyline(const PlotPolyline& l) override {
    for (std::size_t i = 1; i < l.points.size(); ++i)
      stroke(l.points[i - 1][0], l.points[i - 1][1], l.points[i][0], l.points[i][1], 0.5 * l.width, l.colour);
  }
  void dot(const PlotDot& d) override { stroke(d.x, d.y, d.x, d.y, d.radius, d.colour); }
  // A ring as the capsules of a 16-gon: the renderer has no ring of its own.
  void ring(const PlotRing& r) override {
    const double c = r.radius - 0.5 * r.width, step = 2 * std::numbers::pi / 16;
    for (int k = 0; k < 16; ++k)
      stroke(r.x + c * std::cos(k * step), r.y + c * std::sin(k * step), r.x + c * std::cos((k + 1) * step),
             r.y + c * std::sin((k + 1) * step), 0.5 * r.width, r.colour);
  }
  void text(const PlotText& t) override { paint_.text(t.text, t.box.x, height_ - t.box.y, t.colour); }

 private:
  Painter paint_;
  double height_;
  void stroke(double x0, double y0, double x1, double y1, double half_width, Rgb8 c) {
    paint_.stroke(x0, height_ - y0, x1, height_ - y1, half_width, c);
  }
};

}  // namespace

PlotLook png_plot_look(int width, int height, const Style& st, const FontAtlas& font) {
  PlotLook look;
  const double k = font.scale();
  look.line_height = 13.0 * k;
  look.row_gap = std::round(13.0 * k * 1.3) - 13.0 * k;
  look.text_width = [&font](std::string_view s) { return static_cast<double>(font.text_width(s)); };
  look.margin = std::max(6.0, std::round(0.03 * std::min(width, height)));
  look.pen = k;
  look.data_pen = 2 * k;
  look.point_scale = k;
  look.area = st.cell, look.grid = {50, 51, 60}, look.axis = st.outline, look.text = st.text;
  return look;
}

PlotLayout png_plot_layout(const PlotSpec& spec, int width, int height, const Style& style, const FontAtlas& font) {
  return lay_out_plot(spec, width, height, png_plot_look(width, height, style, font));
}

DrawList plot_draw_list(const PlotLayout& layout, const FontAtlas& font) {
  DrawList list;
  list.width = static_cast<int>(layout.width), list.height = static_cast<int>(layout.height);
  list.view = View{};  // the identity: world units are pixels
  list.pixel_to_ndc = {2.0f / list.width, 2.0f / list.height, -1.0f, -1.0f};
  list.world_to_ndc = list.pixel_to_ndc;
  list.scissor = {0, 0, list.width, list.height};
  list.colormap = "viridis";
  list.font_scale = font.scale();
  DrawListPainter painter(list, font);
  paint(layout, painter);
  list.stats.quads = list.background.size() + list.overlay.size();
  list.stats.glyphs = list.glyphs.size();
  return list;
}

DrawList build_plot(const PlotSpec& spec, const Style& style, int width, int height, const FontAtlas& font) {
  return plot_draw_list(png_plot_layout(spec, width, height, style, font), font);
}

}  // namespace granular::render
