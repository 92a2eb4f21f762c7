#include "gui/plots.hpp"

#include <algorithm>
#include <cmath>

namespace granular::gui {
namespace {

ImU32 im(render::Rgb8 c) { return IM_COL32(c.r, c.g, c.b, 255); }

// The primitives into the window's draw list, offset to the plot's origin.
class DrawListPainter final : public render::PlotPainter {
 public:
  DrawListPainter(ImDrawList* dl, ImVec2 origin) : dl_(dl), o_(origin) {}
  void rect(const render::PlotRect& r) override {
    dl_->AddRectFilled(at(r.box.x, r.box.y), at(r.box.right(), r.box.bottom()), im(r.colour));
  }
  void polyline(const render::PlotPolyline& l) override {
    std::vector<ImVec2> p;
    for (const auto& q : l.points) p.push_back(at(q[0], q[1]));
    dl_->AddPolyline(p.data(), static_cast<int>(p.size()), im(l.colour), 0, static_cast<float>(l.width));
  }
  void dot(const render::PlotDot& d) override { dl_->AddCircleFilled(at(d.x, d.y), static_cast<float>(d.radius), im(d.colour)); }
  void ring(const render::PlotRing& r) override {
    dl_->AddCircle(at(r.x, r.y), static_cast<float>(r.radius - 0.5 * r.width), im(r.colour), 12, static_cast<float>(r.width));
  }
  void text(const render::PlotText& t) override { dl_->AddText(at(t.box.x, t.box.y), im(t.colour), t.text.c_str()); }

 private:
  ImDrawList* dl_;
  ImVec2 o_;
  ImVec2 at(double x, double y) const { return {o_.x + static_cast<float>(x), o_.y + static_cast<float>(y)}; }
};

}  // namespace

render::PlotLook plot_look() {
  render::PlotLook look;
  look.line_height = ImGui::GetTextLineHeight();
  look.text_width = [](std::string_view s) {
    return static_cast<double>(ImGui::CalcTextSize(s.data(), s.data() + s.size()).x);
  };
  look.point_scale = ImGui::GetFontSize() / 13.0;  // the points grow with the text (HiDPI)
  look.pen = std::max(1.0, std::round(look.point_scale));
  look.data_pen = 1.5 * look.pen;
  return look;
}

void paint_plot(ImDrawList* dl, ImVec2 origin, const render::PlotLayout& layout) {
  DrawListPainter painter(dl, origin);
  render::paint(layout, painter);
}

namespace {

// The layout's boxes, on the screen, for the tests.
void record(const char* id, const render::PlotSpec& spec, const render::PlotLayout& L, ImVec2 o) {
  DrawnPlot& drawn = drawn_plots()[id];
  drawn = DrawnPlot{};
  auto box = [o](const render::PlotBox& b) {
    return std::array<float, 4>{o.x + static_cast<float>(b.x), o.y + static_cast<float>(b.y), static_cast<float>(b.w),
                                static_cast<float>(b.h)};
  };
  drawn.area = box(L.frame.area);
  for (const auto& [from, to] : {std::pair{&L.x_labels, &drawn.x_labels}, std::pair{&L.y_labels, &drawn.y_labels},
                                 std::pair{&L.marker_labels, &drawn.marker_labels}})
    for (const render::PlotText& t : *from) to->emplace_back(t.text, box(t.box));
  if (L.empty) return;
  for (const render::PlotSeries& s : spec.series)
    drawn.series.push_back({s.label, im(s.colour), s.hollow, static_cast<int>(s.x.size())});
}

// The read-out: the bar under the mouse, or the point nearest it (marked).
void hover(const render::PlotSpec& spec, const render::PlotFrame& f, ImVec2 o) {
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double mx = mouse.x - o.x, my = mouse.y - o.y;
  const render::PlotBox& a = f.area;
  if (!ImGui::IsItemHovered() || mx < a.x || mx > a.right() || my < a.y || my > a.bottom()) return;
  const render::PlotSeries* near_s = nullptr;
  std::size_t near_i = 0;
  double near_d = 12.0;
  for (const render::PlotSeries& s : spec.series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (s.kind == render::PlotSeries::Kind::Bars) {
        const double x0 = f.to_pixel(s.x[i] - 0.5 * s.bar_width, 1)[0], x1 = f.to_pixel(s.x[i] + 0.5 * s.bar_width, 1)[0];
        if (s.y[i] > 0 && mx >= x0 && mx <= x1) {
          ImGui::SetTooltip("%s in [%.3g, %.3g)\n%s = %.4g", spec.x.label.c_str(), s.x[i] - 0.5 * s.bar_width,
                            s.x[i] + 0.5 * s.bar_width, spec.y.label.c_str(), s.y[i]);
          return;
        }
        continue;
      }
      const auto p = f.to_pixel(s.x[i], s.y[i]);
      const double d = std::hypot(p[0] - mx, p[1] - my);
      if (d < near_d) near_d = d, near_s = &s, near_i = i;
    }
  if (!near_s) return;
  const auto p = f.to_pixel(near_s->x[near_i], near_s->y[near_i]);
  ImGui::GetWindowDrawList()->AddCircle({o.x + static_cast<float>(p[0]), o.y + static_cast<float>(p[1])}, 5.0f,
                                        IM_COL32(255, 255, 255, 255), 12, 1.5f);
  ImGui::SetTooltip("%s\n%s = %.5g\n%s = %.5g", near_s->label.c_str(), spec.x.label.c_str(), near_s->x[near_i],
                    spec.y.label.c_str(), near_s->y[near_i]);
}

}  // namespace

std::map<std::string, DrawnPlot>& drawn_plots() {
  static std::map<std::string, DrawnPlot> plots;
  return plots;
}

render::PlotSeries sweep_series(std::string label, ImU32 colour, bool hollow) {
  render::PlotSeries s;
  s.kind = hollow ? render::PlotSeries::Kind::Markers : render::PlotSeries::Kind::MarkedLine;
  s.label = std::move(label);
  s.colour = plot_colour(colour);
  s.hollow = hollow;
  s.radius = hollow ? 4.2 : 2.2;  // a ring 1.6 px wide round 3.4 px
  return s;
}

void plot(const char* id, float height, const render::PlotSpec& spec) {
  const float line = ImGui::GetTextLineHeight();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size{std::max(ImGui::GetContentRegionAvail().x, 50.0f), height + 3.4f * line};
  ImGui::InvisibleButton(id, size);
  const render::PlotLayout L = render::lay_out_plot(spec, size.x, size.y, plot_look());
  paint_plot(ImGui::GetWindowDrawList(), origin, L);
  record(id, spec, L, origin);
  if (!L.empty) hover(spec, L.frame, origin);
}

}  // namespace granular::gui
