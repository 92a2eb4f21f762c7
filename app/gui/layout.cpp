#include "gui/layout.hpp"

#include <algorithm>

namespace granular::gui {

Regions layout_regions(float window_w, float window_h, float content_scale, float line_height, PlotPlace place) {
  Regions r;
  r.scale = content_scale > 0 ? content_scale : 1.0f;
  const float w = std::max(window_w, 1.0f), h = std::max(window_h, 1.0f);
  r.compact = w < 1100.0f * r.scale || h < 760.0f * r.scale;
  r.status_lines = r.compact ? 3 : 2;
  const float status_h = std::min(h, r.status_lines * line_height + 10.0f * r.scale);
  float panel_w = std::clamp(w / 3.0f, 300.0f * r.scale, 520.0f * r.scale);
  panel_w = std::min(panel_w, std::max(0.6f * w, std::min(w, 300.0f * r.scale)));
  r.status = {0, h - status_h, w, status_h};
  r.panel = {w - panel_w, 0, panel_w, h - status_h};
  r.drawing = {0, 0, std::max(0.0f, w - panel_w), h - status_h};
  r.plots_at = place == PlotPlace::Auto ? (r.compact ? PlotPlace::Under : PlotPlace::Panel) : place;
  if (r.plots_at == PlotPlace::Under) {
    const float ph = std::min(r.drawing.h, std::max(0.4f * r.drawing.h, 10.0f * line_height));
    r.plots = {r.drawing.x, r.drawing.y + r.drawing.h - ph, r.drawing.w, ph};
    r.drawing.h -= ph;
  } else if (r.plots_at == PlotPlace::Beside) {
    const float pw = std::min(r.drawing.w, std::max(0.4f * r.drawing.w, 240.0f * r.scale));
    r.plots = {r.drawing.x + r.drawing.w - pw, r.drawing.y, pw, r.drawing.h};
    r.drawing.w -= pw;
  }
  return r;
}

}  // namespace granular::gui
