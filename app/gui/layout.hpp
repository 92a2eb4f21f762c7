// The window as regions that resize together: the drawing on the left, the panel
// on the right, the status bar along the bottom, and the plots in the panel or
// docked under or beside the drawing. Pure arithmetic on the window's size (ImGui
// units: screen pixels on X11) and the monitor's content scale, so it is tested
// without a window (tests/gui/test_layout.cpp).
#pragma once

#include "granular/enum_names.hpp"

namespace granular::gui {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;  // top left, ImGui's y down
  bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

// Where the plots go. Auto docks them under the drawing on a small window (a
// projector's 800 x 600 or 1024 x 768), where in the panel they were a scroll away
// from everything else, so the packing and its Z and P could not be seen together.
enum class PlotPlace { Auto, Panel, Under, Beside };
// Its names (gui.toml's `plots`) and labels (the Plots section's choice).
inline constexpr EnumName<PlotPlace> kPlotPlaceNames[] = {
    {PlotPlace::Auto, "auto", "auto"},
    {PlotPlace::Panel, "panel", "in this panel"},
    {PlotPlace::Under, "under", "under the drawing"},
    {PlotPlace::Beside, "beside", "beside the drawing"},
};

}  // namespace granular::gui

template <>
inline constexpr std::span<const granular::EnumName<granular::gui::PlotPlace>>
    granular::enum_names<granular::gui::PlotPlace>{granular::gui::kPlotPlaceNames};

namespace granular::gui {

struct Regions {
  Rect drawing, panel, status;
  Rect plots;                        // empty when the plots are in the panel
  PlotPlace plots_at = PlotPlace::Panel;  // where they are (Auto resolved)
  bool compact = false;              // a small window: the panel's controls packed tighter
  int status_lines = 2;
  float scale = 1;                   // the content scale the sizes were made for
};

// A window smaller than 1100 x 760 (times the content scale) is compact: Auto puts
// the plots under the drawing and the status bar gets a third line. The panel is a
// third of the width, at least 300 and at most 520 units times the content scale
// (and never more than 60% of the window); the status bar two or three text lines
// tall. Docked under, the plots take 40% of the drawing's height (at least 10
// lines); beside, 40% of its width (at least 240 units). A window too small for
// all keeps the panel and the bar, the drawing shrinking to nothing.
Regions layout_regions(float window_w, float window_h, float content_scale, float line_height,
                       PlotPlace place = PlotPlace::Auto);

}  // namespace granular::gui
