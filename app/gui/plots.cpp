#include "gui/plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "render/ticks.hpp"

namespace granular::gui {
namespace {

constexpr ImU32 kAxis = IM_COL32(120, 120, 132, 255);
constexpr ImU32 kText = IM_COL32(175, 175, 185, 255);
constexpr ImU32 kGrid = IM_COL32(60, 60, 70, 255);

struct Frame {
  ImVec2 p0, p1;    // the data area
  double x0, x1, y0, y1;  // in axis units (log10 for a log axis)
  bool log_x, log_y;
  float px(double x) const {
    const double t = log_x ? std::log10(std::max(x, 1e-300)) : x;
    return p0.x + static_cast<float>((t - x0) / (x1 - x0)) * (p1.x - p0.x);
  }
  float py(double y) const {
    const double t = log_y ? std::log10(std::max(y, 1e-300)) : y;
    return p1.y - static_cast<float>((t - y0) / (y1 - y0)) * (p1.y - p0.y);
  }
};

std::array<float, 4> box(ImVec2 at, ImVec2 size) { return {at.x, at.y, size.x, size.y}; }

// The title line, the markers' labels, the box, ticks and titles; returns the data area's frame.
Frame axes(const PlotSpec& spec, double x0, double x1, double y0, double y1, const std::vector<Series>* legend) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float line = ImGui::GetTextLineHeight();
  const float width = ImGui::GetContentRegionAvail().x;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton(spec.id, ImVec2(std::max(width, 50.0f), spec.height + 3.4f * line));
  DrawnPlot& drawn = drawn_plots()[spec.id];
  drawn = DrawnPlot{};
  // Title and legend above the data: on one line when both fit, else the legend
  // on the next (the plot is drawn a line lower, within the same height).
  dl->AddText(origin, kText, spec.y_title.c_str());
  float legend_w = 0;
  if (legend)
    for (const Series& s : *legend)
      if (!s.label.empty() && !s.x.empty()) legend_w += ImGui::CalcTextSize(s.label.c_str()).x + 10;
  const bool own_line = legend_w > 0 && ImGui::CalcTextSize(spec.y_title.c_str()).x + 12 + legend_w > width;
  if (legend) {
    float x = origin.x + width;
    const float y = own_line ? origin.y + line : origin.y;
    for (auto it = legend->rbegin(); it != legend->rend(); ++it) {
      if (it->label.empty() || it->x.empty()) continue;  // no data, no entry
      x -= ImGui::CalcTextSize(it->label.c_str()).x + 10;
      dl->AddText({x, y}, it->colour, it->label.c_str());
    }
  }
  // A line for each marker's label between the legend and the data, so that no
  // label lies on a curve (#30 item 9); the data is that much shorter, the plot
  // as tall as ever.
  const float marker_lines = static_cast<float>(spec.markers.size());
  const float label_w = ImGui::CalcTextSize("-0.0000").x;
  const float top = origin.y + (own_line ? 2 : 1) * line + 2 + marker_lines * line;
  Frame f;
  f.p0 = {origin.x + label_w + 6, top};
  f.p1 = {origin.x + width - 4, std::max(top + 2 * line, top + spec.height - (own_line ? line : 0) - marker_lines * line)};
  f.log_x = spec.log_x, f.log_y = spec.log_y;
  f.x0 = x0, f.x1 = x1, f.y0 = y0, f.y1 = y1;
  drawn.area = {f.p0.x, f.p0.y, f.p1.x - f.p0.x, f.p1.y - f.p0.y};
  dl->AddRectFilled(f.p0, f.p1, IM_COL32(20, 20, 24, 255));
  auto value = [](double t, bool log) { return log ? std::pow(10.0, t) : t; };
  // The one tick rule (render/ticks.hpp); the labels never overlap, nor leave the
  // area's side of the plot (y: within its height, clear of the x labels below).
  render::AxisRoom yroom;
  yroom.length = f.p1.y - f.p0.y;
  yroom.extent = [line](const std::string&) { return static_cast<double>(line); };
  yroom.gap = 1;
  for (const render::AxisTick& t : render::axis_ticks(value(y0, spec.log_y), value(y1, spec.log_y), spec.log_y, yroom)) {
    const float y = f.p1.y - static_cast<float>(t.at);
    dl->AddLine({f.p0.x, y}, {f.p1.x, y}, kGrid);
    dl->AddLine({f.p0.x - 4, y}, {f.p0.x, y}, kAxis);
    if (t.label.empty()) continue;
    const ImVec2 size = ImGui::CalcTextSize(t.label.c_str());
    const ImVec2 at{f.p0.x - 6 - size.x, f.p1.y - static_cast<float>(t.label_from) - line};
    dl->AddText(at, kText, t.label.c_str());
    drawn.y_labels.emplace_back(t.label, box(at, size));
  }
  render::AxisRoom xroom;
  xroom.length = f.p1.x - f.p0.x;
  xroom.extent = [](const std::string& s) { return static_cast<double>(ImGui::CalcTextSize(s.c_str()).x); };
  xroom.gap = ImGui::CalcTextSize("  ").x;
  xroom.overhang_lo = label_w;  // under the y labels
  for (const render::AxisTick& t : render::axis_ticks(value(x0, spec.log_x), value(x1, spec.log_x), spec.log_x, xroom)) {
    const float x = f.p0.x + static_cast<float>(t.at);
    dl->AddLine({x, f.p0.y}, {x, f.p1.y}, kGrid);
    dl->AddLine({x, f.p1.y}, {x, f.p1.y + 4}, kAxis);
    if (t.label.empty()) continue;
    const ImVec2 size = ImGui::CalcTextSize(t.label.c_str());
    const ImVec2 at{f.p0.x + static_cast<float>(t.label_from), f.p1.y + 4};
    dl->AddText(at, kText, t.label.c_str());
    drawn.x_labels.emplace_back(t.label, box(at, size));
  }
  dl->AddRect(f.p0, f.p1, kAxis);
  const float xt = ImGui::CalcTextSize(spec.x_title.c_str()).x;
  dl->AddText({f.p1.x - xt, f.p1.y + 4 + line}, kText, spec.x_title.c_str());
  return f;
}

// Each marker a dashed line over the data, its label on a line of its own above
// the data (axes() left the room), beside the line, never wrapped.
void markers(const PlotSpec& spec, const Frame& f) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float line = ImGui::GetTextLineHeight();
  float label_y = f.p0.y - static_cast<float>(spec.markers.size()) * line;
  DrawnPlot& drawn = drawn_plots()[spec.id];
  for (const Marker& m : spec.markers) {
    const float x = f.px(m.x);
    const float y = label_y;
    label_y += line;
    if (!(x >= f.p0.x && x <= f.p1.x)) continue;
    for (float yy = f.p0.y; yy < f.p1.y; yy += 6) dl->AddLine({x, yy}, {x, std::min(yy + 3, f.p1.y)}, m.colour, 1.5f);
    const ImVec2 size = ImGui::CalcTextSize(m.label.c_str());
    const float lx = x + 3 + size.x < f.p1.x ? x + 3 : std::max(f.p0.x - 6, x - 3 - size.x);
    dl->AddText({lx, y}, m.colour, m.label.c_str());
    drawn.marker_labels.emplace_back(m.label, box({lx, y}, size));
  }
}

void record_series(const PlotSpec& spec, const std::vector<Series>& series) {
  DrawnPlot& drawn = drawn_plots()[spec.id];
  for (const Series& s : series) drawn.series.push_back({s.label, s.colour, s.hollow, static_cast<int>(s.x.size())});
}

}  // namespace

std::map<std::string, DrawnPlot>& drawn_plots() {
  static std::map<std::string, DrawnPlot> plots;
  return plots;
}

void line_plot(const PlotSpec& spec, const std::vector<Series>& series) {
  auto ok = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!spec.log_x || x > 0) && (!spec.log_y || y > 0);
  };
  auto tx = [&](double v) { return spec.log_x ? std::log10(v) : v; };
  auto ty = [&](double v) { return spec.log_y ? std::log10(v) : v; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (ok(s.x[i], s.y[i])) {
        x0 = std::min(x0, tx(s.x[i])), x1 = std::max(x1, tx(s.x[i]));
        y0 = std::min(y0, ty(s.y[i])), y1 = std::max(y1, ty(s.y[i]));
      }
  if (spec.h_line && (!spec.log_y || *spec.h_line > 0)) y0 = std::min(y0, ty(*spec.h_line)), y1 = std::max(y1, ty(*spec.h_line));
  for (const Marker& m : spec.markers)
    if (std::isfinite(x0) && (!spec.log_x || m.x > 0)) x0 = std::min(x0, tx(m.x)), x1 = std::max(x1, tx(m.x));
  if (spec.x_span && std::isfinite(x0) && (!spec.log_x || spec.x_span->first > 0))
    x0 = std::min(x0, tx(spec.x_span->first)), x1 = std::max(x1, tx(spec.x_span->second));
  if (!std::isfinite(x0) || !std::isfinite(y0)) {
    const Frame f = axes(spec, 0, 1, 0, 1, &series);
    ImGui::GetWindowDrawList()->AddText({f.p0.x + 6, f.p0.y + 6}, kText, "no data yet");
    return;
  }
  const double xpad = x1 - x0 < 1e-12 ? 0.5 : 0.03 * (x1 - x0);
  const double ypad = y1 - y0 < 1e-12 ? 0.5 : 0.06 * (y1 - y0);
  const Frame f = axes(spec, x0 - xpad, x1 + xpad, y0 - ypad, y1 + ypad, &series);
  record_series(spec, series);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float scale = ImGui::GetFontSize() / 13.0f;  // the points grow with the text (HiDPI)
  dl->PushClipRect(f.p0, f.p1, true);
  if (spec.h_line && (!spec.log_y || *spec.h_line > 0)) {
    const float y = f.py(*spec.h_line);
    dl->AddLine({f.p0.x, y}, {f.p1.x, y}, IM_COL32(220, 80, 80, 200));
    // A label wider than a quarter of the plot would cover its data: the line alone then.
    const float label_w = ImGui::CalcTextSize(spec.h_line_label.c_str()).x;
    if (!spec.h_line_label.empty() && (!spec.h_line_label_right || 4 * label_w < f.p1.x - f.p0.x)) {
      const float lx = spec.h_line_label_right ? f.p1.x - 4 - label_w : f.p0.x + 4;
      dl->AddText({lx, y - ImGui::GetTextLineHeight()}, IM_COL32(220, 80, 80, 230), spec.h_line_label.c_str());
    }
  }
  // The point nearest the mouse, for the read-out.
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const bool hover = ImGui::IsItemHovered() && mouse.x >= f.p0.x && mouse.x <= f.p1.x && mouse.y >= f.p0.y && mouse.y <= f.p1.y;
  const Series* near_s = nullptr;
  std::size_t near_i = 0;
  float near_d = 12.0f;
  for (const Series& s : series) {
    ImVec2 prev{};
    bool have_prev = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!ok(s.x[i], s.y[i])) {
        have_prev = false;
        continue;
      }
      const ImVec2 p{f.px(s.x[i]), f.py(s.y[i])};
      if (have_prev && !s.points_only) dl->AddLine(prev, p, s.colour, 1.5f);
      if (s.hollow) dl->AddCircle(p, 3.4f * scale, s.colour, 12, 1.6f * scale);
      else dl->AddCircleFilled(p, 2.2f * scale, s.colour);
      prev = p, have_prev = true;
      const float d = std::hypot(p.x - mouse.x, p.y - mouse.y);
      if (hover && d < near_d) near_d = d, near_s = &s, near_i = i;
    }
  }
  dl->PopClipRect();
  markers(spec, f);
  if (near_s) {
    const ImVec2 p{f.px(near_s->x[near_i]), f.py(near_s->y[near_i])};
    dl->AddCircle(p, 5.0f, IM_COL32(255, 255, 255, 255), 12, 1.5f);
    ImGui::SetTooltip("%s\n%s = %.5g\n%s = %.5g", near_s->label.c_str(), spec.x_title.c_str(), near_s->x[near_i],
                      spec.y_title.c_str(), near_s->y[near_i]);
  }
}

void histogram_plot(const PlotSpec& spec_in, const std::vector<double>& edges, const std::vector<double>& heights,
                    ImU32 colour) {
  PlotSpec spec = spec_in;
  spec.log_y = true;
  double y0 = INFINITY, y1 = -INFINITY;
  for (double h : heights)
    if (h > 0) y0 = std::min(y0, std::log10(h)), y1 = std::max(y1, std::log10(h));
  if (edges.size() < 2 || !std::isfinite(y0)) {
    const Frame f = axes(spec, 0, 1, 0, 1, nullptr);
    ImGui::GetWindowDrawList()->AddText({f.p0.x + 6, f.p0.y + 6}, kText, "no contacts yet");
    return;
  }
  if (y1 - y0 < 1) y0 = y1 - 1;
  const Frame f = axes(spec, edges.front(), edges.back(), y0 - 0.2, y1 + 0.2, nullptr);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  int hovered = -1;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (std::size_t k = 0; k + 1 < edges.size() && k < heights.size(); ++k) {
    if (!(heights[k] > 0)) continue;
    const float xa = f.px(edges[k]) + 1, xb = f.px(edges[k + 1]) - 1, y = f.py(heights[k]);
    dl->AddRectFilled({xa, y}, {std::max(xa + 1, xb), f.p1.y}, colour);
    if (ImGui::IsItemHovered() && mouse.x >= xa && mouse.x <= xb) hovered = static_cast<int>(k);
  }
  markers(spec, f);
  if (hovered >= 0)
    ImGui::SetTooltip("%s in [%.3g, %.3g)\n%s = %.4g", spec.x_title.c_str(), edges[hovered], edges[hovered + 1],
                      spec.y_title.c_str(), heights[hovered]);
}

}  // namespace granular::gui
