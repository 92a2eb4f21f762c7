// The GUI's plots (app/gui/plots.hpp) in an ImGui context without a window: a
// plot draws the one layout's primitives (render/plot_layout.hpp), nothing
// else, inside its item, and reports the layout's boxes to the X-event tests.
#include <gtest/gtest.h>

#include <cmath>

#include "gui/plots.hpp"

namespace granular::gui {
namespace {

struct Context {
  Context() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = {900, 600};
    io.DeltaTime = 1.0f / 60;
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    ImGui::NewFrame();
    ImGui::SetNextWindowPos({0, 0});
    ImGui::SetNextWindowSize({600, 500});
    ImGui::Begin("plots", nullptr, ImGuiWindowFlags_NoDecoration);
  }
  ~Context() {
    ImGui::End();
    ImGui::EndFrame();
    ImGui::DestroyContext();
  }
};

render::PlotSpec sweep_spec() {
  render::PlotSpec s;
  s.x = {"nu - nu_J", true};
  s.y = {"Z_rf - 4 (contacts per grain)", true};
  render::PlotSeries up = sweep_series("Z_rf - 4", IM_COL32(120, 190, 255, 255));
  render::PlotSeries down = sweep_series("decompressing", IM_COL32(255, 110, 200, 255), true);
  for (int i = 0; i <= 12; ++i) {
    const double x = 1e-4 * std::pow(10.0, 0.25 * i);
    up.x.push_back(x), up.y.push_back(2 * std::sqrt(x));
    down.x.push_back(x), down.y.push_back(1.5 * std::sqrt(x));
  }
  s.series = {up, down};
  s.markers = {{3e-3, "nu_c 0.8412 (onset + P fit)"}};
  s.h_line = render::PlotHLine{0.05, "a threshold", true};
  return s;
}

std::array<float, 4> on_screen(const render::PlotBox& b, ImVec2 o) {
  return {o.x + static_cast<float>(b.x), o.y + static_cast<float>(b.y), static_cast<float>(b.w), static_cast<float>(b.h)};
}

TEST(GuiPlots, APlotDrawsItsLayoutAndReportsItsBoxes) {
  Context context;
  const render::PlotSpec spec = sweep_spec();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const int before = dl->VtxBuffer.Size;
  plot("z_plot", 120, spec);
  const int drawn = dl->VtxBuffer.Size - before;
  const ImVec2 o = ImGui::GetItemRectMin(), end = ImGui::GetItemRectMax();
  const render::PlotLayout L = render::lay_out_plot(spec, end.x - o.x, end.y - o.y, plot_look());

  // The same layout painted alone gives the very vertices the plot drew.
  ImDrawList alone(ImGui::GetDrawListSharedData());
  alone._ResetForNewFrame();
  alone.PushClipRectFullScreen();
  alone.PushTextureID(ImGui::GetIO().Fonts->TexID);
  paint_plot(&alone, o, L);
  ASSERT_GT(drawn, 0);
  EXPECT_EQ(alone.VtxBuffer.Size, drawn);
  for (int i = before; i < dl->VtxBuffer.Size; ++i) {
    const ImVec2 p = dl->VtxBuffer[i].pos;
    EXPECT_TRUE(p.x >= o.x - 1 && p.x <= end.x + 1 && p.y >= o.y - 1 && p.y <= end.y + 1)
        << "a vertex at " << p.x << ", " << p.y << " leaves the plot's item";
  }

  // The tests' boxes are the layout's, where the item is.
  const DrawnPlot& d = drawn_plots().at("z_plot");
  EXPECT_EQ(d.area, on_screen(L.frame.area, o));
  for (const auto& [ours, theirs] : {std::pair{&d.x_labels, &L.x_labels}, std::pair{&d.y_labels, &L.y_labels},
                                     std::pair{&d.marker_labels, &L.marker_labels}}) {
    ASSERT_EQ(ours->size(), theirs->size());
    for (std::size_t i = 0; i < ours->size(); ++i) {
      EXPECT_EQ((*ours)[i].first, (*theirs)[i].text);
      EXPECT_EQ((*ours)[i].second, on_screen((*theirs)[i].box, o));
    }
  }
  EXPECT_GE(d.x_labels.size(), 2u);
  EXPECT_GE(d.y_labels.size(), 2u);
  ASSERT_EQ(d.series.size(), 2u);
  EXPECT_TRUE(d.series[1].hollow);
  EXPECT_EQ(d.series[1].points, 13);
  EXPECT_EQ(d.series[1].colour, IM_COL32(255, 110, 200, 255));
}

}  // namespace
}  // namespace granular::gui
