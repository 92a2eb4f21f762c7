// The plots in the GUI (Debian 12 has no ImPlot): a render::PlotSpec laid out
// by the one plot layout (render/plot_layout.hpp: the PNGs' too) with ImGui's
// font, painted with ImGui's draw list, and a read-out of the point under the
// mouse.
#pragma once

#include <imgui.h>

#include <array>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "render/plot_layout.hpp"

namespace granular::gui {

// An ImGui colour (its alpha dropped) as the plot spec's.
inline render::Rgb8 plot_colour(ImU32 c) {
  return {static_cast<std::uint8_t>(c & 0xFF), static_cast<std::uint8_t>((c >> 8) & 0xFF),
          static_cast<std::uint8_t>((c >> 16) & 0xFF)};
}

// A sweep's states: a line with a dot at each, or (hollow) rings alone.
render::PlotSeries sweep_series(std::string label, ImU32 colour, bool hollow = false);

// ImGui's current font and the pens for it, as the layout takes them.
render::PlotLook plot_look();
// The layout's primitives into a draw list, its frame's top left at origin.
void paint_plot(ImDrawList* dl, ImVec2 origin, const render::PlotLayout& layout);

// The plot as an item `height` tall for its data plus 3.4 lines of titles and
// ticks, as wide as the window's content.
void plot(const char* id, float height, const render::PlotSpec& spec);

// What the plots drew where in this frame, by id, for the tests' state (the X-event
// tests measure the labels' boxes): the data area and each box x, y, w, h.
struct DrawnPlot {
  std::array<float, 4> area{};
  std::vector<std::pair<std::string, std::array<float, 4>>> x_labels, y_labels, marker_labels;
  struct Shown {
    std::string label;
    ImU32 colour;
    bool hollow;
    int points;
  };
  std::vector<Shown> series;
};
std::map<std::string, DrawnPlot>& drawn_plots();  // the app clears it each frame

}  // namespace granular::gui
