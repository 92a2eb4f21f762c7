#include "gui/layout.hpp"

#include <algorithm>

namespace granular::gui {

Regions layout_regions(float window_w, float window_h, float content_scale, float line_height) {
  Regions r;
  r.scale = content_scale > 0 ? content_scale : 1.0f;
  const float w = std::max(window_w, 1.0f), h = std::max(window_h, 1.0f);
  const float status_h = std::min(h, 2.0f * line_height + 10.0f * r.scale);
  float panel_w = std::clamp(w / 3.0f, 300.0f * r.scale, 520.0f * r.scale);
  panel_w = std::min(panel_w, std::max(0.6f * w, std::min(w, 300.0f * r.scale)));
  r.status = {0, h - status_h, w, status_h};
  r.panel = {w - panel_w, 0, panel_w, h - status_h};
  r.drawing = {0, 0, std::max(0.0f, w - panel_w), h - status_h};
  return r;
}

}  // namespace granular::gui
