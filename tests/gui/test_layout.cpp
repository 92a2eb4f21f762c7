// The window's regions (app/gui/layout.hpp): they tile the window at every size,
// and a projector's window gets the plots docked beside the drawing it explains.
#include <gtest/gtest.h>

#include <initializer_list>
#include <utility>

#include "gui/layout.hpp"

namespace granular::gui {
namespace {

constexpr float kLine = 17.0f;  // ImGui's default font's line with spacing

bool overlap(const Rect& a, const Rect& b) {
  return a.w > 0 && a.h > 0 && b.w > 0 && b.h > 0 && a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h &&
         b.y < a.y + a.h;
}

double area(const Rect& r) { return static_cast<double>(r.w) * r.h; }

TEST(Layout, RegionsTileTheWindowAtEverySizeAndPlace) {
  for (const auto& [w, h] : {std::pair{800.0f, 600.0f}, {1024.0f, 768.0f}, {1280.0f, 720.0f}, {1600.0f, 900.0f},
                             {2560.0f, 1600.0f}, {320.0f, 240.0f}})
    for (PlotPlace place : {PlotPlace::Auto, PlotPlace::Panel, PlotPlace::Under, PlotPlace::Beside}) {
      SCOPED_TRACE(::testing::Message() << w << "x" << h << " " << to_string(place));
      const Regions r = layout_regions(w, h, 1.0f, kLine, place);
      const Rect parts[] = {r.drawing, r.panel, r.status, r.plots};
      double sum = 0;
      for (int i = 0; i < 4; ++i) {
        sum += area(parts[i]);
        EXPECT_GE(parts[i].x, 0.0f);
        EXPECT_GE(parts[i].y, 0.0f);
        EXPECT_LE(parts[i].x + parts[i].w, w + 1e-3f);
        EXPECT_LE(parts[i].y + parts[i].h, h + 1e-3f);
        for (int j = i + 1; j < 4; ++j) EXPECT_FALSE(overlap(parts[i], parts[j])) << i << " and " << j;
      }
      EXPECT_NEAR(sum, static_cast<double>(w) * h, 1.0);  // nothing of the window left over
      EXPECT_NE(r.plots_at, PlotPlace::Auto);
      EXPECT_EQ(r.plots_at == PlotPlace::Panel, r.plots.w == 0.0f);
    }
}

TEST(Layout, AProjectorsWindowDocksThePlotsUnderTheDrawing) {
  for (const auto& [w, h] : {std::pair{800.0f, 600.0f}, {1024.0f, 768.0f}, {1280.0f, 720.0f}}) {
    const Regions r = layout_regions(w, h, 1.0f, kLine);
    EXPECT_TRUE(r.compact) << w << "x" << h;
    EXPECT_EQ(r.plots_at, PlotPlace::Under);
    EXPECT_EQ(r.status_lines, 3);
    EXPECT_EQ(r.plots.x, r.drawing.x);
    EXPECT_EQ(r.plots.w, r.drawing.w);
    EXPECT_EQ(r.plots.y, r.drawing.y + r.drawing.h);  // right under it
    EXPECT_GE(r.plots.h, 10 * kLine);                 // one row of plots with their titles
    EXPECT_GE(r.drawing.h, r.plots.h);                // the packing stays the larger
  }
  // Large windows keep the plots in the panel, the bar two lines.
  for (const auto& [w, h] : {std::pair{1600.0f, 900.0f}, {2560.0f, 1600.0f}}) {
    const Regions r = layout_regions(w, h, 1.0f, kLine);
    EXPECT_FALSE(r.compact);
    EXPECT_EQ(r.plots_at, PlotPlace::Panel);
    EXPECT_EQ(r.status_lines, 2);
  }
  // A HiDPI monitor's 1600 x 1200 at content scale 2 is a small window in its units.
  EXPECT_TRUE(layout_regions(1600, 1200, 2.0f, 2 * kLine).compact);
}

TEST(Layout, BesideTheDrawingTakesItsRightSideAtFullHeight) {
  const Regions r = layout_regions(1600, 900, 1.0f, kLine, PlotPlace::Beside);
  EXPECT_EQ(r.plots.x, r.drawing.x + r.drawing.w);
  EXPECT_EQ(r.plots.h, r.drawing.h);
  EXPECT_EQ(r.plots.x + r.plots.w, r.panel.x);
  EXPECT_GE(r.plots.w, 240.0f);
}

TEST(Layout, PlacesReadBackByName) {
  for (PlotPlace p : {PlotPlace::Auto, PlotPlace::Panel, PlotPlace::Under, PlotPlace::Beside})
    EXPECT_EQ(enum_from_name<PlotPlace>(to_string(p)), p);
  EXPECT_FALSE(enum_from_name<PlotPlace>("below"));
  EXPECT_FALSE(enum_from_name<PlotPlace>(""));
}

}  // namespace
}  // namespace granular::gui
