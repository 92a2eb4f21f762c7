// The window as three regions that resize together: the drawing on the left, the
// panel on the right, the status bar along the bottom. Pure arithmetic on the
// window's size (ImGui units: screen pixels on X11) and the monitor's content
// scale, so it is tested without a window.
#pragma once

namespace granular::gui {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;  // top left, ImGui's y down
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

struct Regions {
  Rect drawing, panel, status;
  float scale = 1;  // the content scale the sizes were made for
};

// The panel is a third of the width, at least 300 and at most 520 units times the
// content scale (and never more than 60% of the window); the status bar two text
// lines tall. A window too small for both keeps the panel and the bar, the
// drawing shrinking to nothing.
Regions layout_regions(float window_w, float window_h, float content_scale, float line_height);

}  // namespace granular::gui
