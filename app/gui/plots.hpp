// Line plots and a histogram drawn with ImGui's draw list (Debian 12 has no
// ImPlot): ticks at round values (decades on a log axis), axis titles with units
// outside the data, labelled vertical markers (nu_c, nu_J), a legend above the
// data, and a read-out of the point under the mouse.
#pragma once

#include <imgui.h>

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
};

struct Marker {
  double x = 0;
  std::string label;  // shown at the top of the line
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

// Round tick values covering [lo, hi]: 1, 2 or 5 times a power of ten apart, or
// the decades of a log axis (exponents). Exposed for tests.
std::vector<double> nice_ticks(double lo, double hi, bool log, int target = 5);

}  // namespace granular::gui
