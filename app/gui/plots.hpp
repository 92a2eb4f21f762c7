// Line plots and a histogram drawn with ImGui's draw list (Debian 12 has no
// ImPlot): ticks by the one rule the headless plots have too (render/ticks.hpp:
// decades, and 2 and 5 between, on a log axis; labels that never overlap), axis
// titles with units outside the data, labelled vertical markers (nu_c, nu_J) whose
// labels stand above the data, a legend above that, and a read-out of the point
// under the mouse.
#pragma once

#include <imgui.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granular::gui {

struct Series {
  std::vector<double> x, y;
  ImU32 colour = IM_COL32(255, 255, 255, 255);
  std::string label;
  bool points_only = false;
  bool hollow = false;  // rings, not dots: the decompression branch, told apart from the compression's
};

struct Marker {
  double x = 0;
  std::string label;  // above the data, beside the line
  ImU32 colour = IM_COL32(240, 200, 60, 230);
};

struct PlotSpec {
  const char* id = "plot";
  float height = 140;
  bool log_x = false, log_y = false;
  std::string x_title, y_title;        // with units, e.g. "nu (packing fraction)"
  std::vector<Marker> markers;         // vertical
  std::optional<double> h_line;        // horizontal, e.g. the relaxation threshold
  std::optional<std::pair<double, double>> x_span;  // always shown (the sweep's nu range), data beyond it too
  std::string h_line_label;
  bool h_line_label_right = false;     // at the right end of the line (default: the left)
};

void line_plot(const PlotSpec& spec, const std::vector<Series>& series);

// Bars over [edges[k], edges[k+1]) with heights counts[k] (a density), log y.
void histogram_plot(const PlotSpec& spec, const std::vector<double>& edges, const std::vector<double>& heights,
                    ImU32 colour);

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
