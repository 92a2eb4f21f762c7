// A plot as plain data: what it shows, not how. The one spec of every plot, the
// GUI's (gui/plots.hpp) and the PNGs' (ensemble_plots.hpp, the CLI's D(omega)).
//
// Design note. A plot goes spec -> layout -> primitives -> painter. The layout
// (plot_layout.hpp) places everything in a frame of given pixel size with the
// painter's font metrics and turns it into rectangles, polylines, dots, rings
// and text; a painter only draws those: the ImGui draw list in the GUI, the
// renderer's draw list for a PNG (plot_draw_list.hpp). So both show the same
// ticks, labels, legend and markers by the same rules.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "render/colormap.hpp"

namespace granular::render {

struct PlotSeries {
  // MarkedLine: a line through the points with a marker at each (a sweep's states).
  enum class Kind { Markers, Line, Dashed, Bars, MarkedLine };
  Kind kind = Kind::Markers;
  std::string label;  // in the legend; "" keeps it out
  Rgb8 colour{230, 230, 235};
  std::vector<double> x, y;
  // Markers: a whisker from low[i] to high[i] at x[i] (empty: none; NaN: none there).
  std::vector<double> low, high;
  double bar_width = 0.0;  // Bars: in x units, centred on x, from 0 to y
  double radius = 4.0;     // Markers, MarkedLine: pixels at a 13 px font
  bool hollow = false;     // rings, not dots (a sweep's way back, told apart from the way up)
};

struct PlotAxis {
  std::string label;  // with units, e.g. "nu (packing fraction)"
  bool log = false;
  double lo = NAN, hi = NAN;  // NaN: from the data (log: its values > 0 only)
  bool whole = false;         // a count: ticks at whole numbers only
};

// A vertical dashed line at x with its label on a line of its own above the
// data, so that no label lies on a curve (nu_c, nu_J).
struct PlotMarker {
  double x = 0;
  std::string label;
  Rgb8 colour{240, 200, 60};
};

// A horizontal line across the data (a threshold), labelled at one end.
struct PlotHLine {
  double y = 0;
  std::string label;
  bool label_right = false;  // on the line at its right end (the default: above the data, as a marker's label)
  Rgb8 colour{220, 80, 80};
};

struct PlotSpec {
  std::string title;
  PlotAxis x, y;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> markers;
  std::optional<PlotHLine> h_line;
  std::optional<std::pair<double, double>> x_span;  // always shown (a sweep's nu range), data beyond it too
  std::vector<std::string> notes;  // lines under the x axis's label
  std::string empty_note;          // in the data area while no series has a point ("no data yet")
};

}  // namespace granular::render
