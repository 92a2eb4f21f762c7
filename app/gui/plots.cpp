#include "gui/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace granular::gui {

void line_plot(const PlotSpec& spec, const std::vector<Series>& series) {
  ImVec2 size = spec.size;
  if (size.x <= 0) size.x = ImGui::GetContentRegionAvail().x;
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 p1{p0.x + size.x, p0.y + size.y};
  ImGui::InvisibleButton(spec.id, size);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(p0, p1, IM_COL32(20, 20, 24, 255));
  dl->AddRect(p0, p1, IM_COL32(90, 90, 100, 255));

  auto ty = [&](double v) { return spec.log_y ? std::log10(std::max(v, 1e-300)) : v; };
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const Series& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (spec.log_y && s.y[i] <= 0)) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, ty(s.y[i])), y1 = std::max(y1, ty(s.y[i]));
    }
  if (spec.h_line) y0 = std::min(y0, ty(*spec.h_line)), y1 = std::max(y1, ty(*spec.h_line));
  if (!std::isfinite(x0)) {
    dl->AddText({p0.x + 6, p0.y + 6}, IM_COL32(150, 150, 160, 255), "no data yet");
    return;
  }
  if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const float pad = 4.0f;
  auto px = [&](double x) { return p0.x + pad + static_cast<float>((x - x0) / (x1 - x0)) * (size.x - 2 * pad); };
  auto py = [&](double y) { return p1.y - pad - static_cast<float>((ty(y) - y0) / (y1 - y0)) * (size.y - 2 * pad); };

  if (spec.h_line) dl->AddLine({p0.x, py(*spec.h_line)}, {p1.x, py(*spec.h_line)}, IM_COL32(220, 80, 80, 200));
  if (spec.v_line && *spec.v_line >= x0 && *spec.v_line <= x1)
    dl->AddLine({px(*spec.v_line), p0.y}, {px(*spec.v_line), p1.y}, IM_COL32(240, 200, 60, 220), 1.5f);
  float legend_y = p0.y + 4;
  for (const Series& s : series) {
    ImVec2 prev{};
    bool have_prev = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || (spec.log_y && s.y[i] <= 0)) {
        have_prev = false;
        continue;
      }
      const ImVec2 p{px(s.x[i]), py(s.y[i])};
      if (have_prev) dl->AddLine(prev, p, s.colour, 1.5f);
      dl->AddCircleFilled(p, 2.0f, s.colour);
      prev = p, have_prev = true;
    }
    if (!s.label.empty()) {
      dl->AddText({p1.x - 8 - ImGui::CalcTextSize(s.label.c_str()).x, legend_y}, s.colour, s.label.c_str());
      legend_y += ImGui::GetTextLineHeight();
    }
  }
  char buf[64];
  auto label = [&](double v) {
    std::snprintf(buf, sizeof buf, spec.log_y ? "1e%.0f" : "%.3g", v);
    return buf;
  };
  dl->AddText({p0.x + 4, p0.y + 2}, IM_COL32(170, 170, 180, 255), label(y1));
  dl->AddText({p0.x + 4, p1.y - ImGui::GetTextLineHeight() - 2}, IM_COL32(170, 170, 180, 255), label(y0));
  std::snprintf(buf, sizeof buf, "%.3g .. %.3g %s", x0, x1, spec.x_label);
  dl->AddText({p0.x + size.x * 0.35f, p1.y - ImGui::GetTextLineHeight() - 2}, IM_COL32(170, 170, 180, 255), buf);
}

}  // namespace granular::gui
