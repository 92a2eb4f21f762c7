// Small line plots drawn with ImGui's draw list (Debian 12 has no ImPlot).
#pragma once

#include <imgui.h>

#include <optional>
#include <string>
#include <vector>

namespace granular::gui {

struct Series {
  std::vector<double> x, y;
  ImU32 colour = IM_COL32(255, 255, 255, 255);
  std::string label;
};

struct PlotSpec {
  const char* id = "plot";
  ImVec2 size{0, 140};
  bool log_y = false;
  std::optional<double> h_line;  // e.g. the relaxation threshold
  std::optional<double> v_line;  // e.g. nu_c
  const char* x_label = "";
};

void line_plot(const PlotSpec& spec, const std::vector<Series>& series);

}  // namespace granular::gui
