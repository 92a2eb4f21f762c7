// Plots as plain data, drawn by the renderer: the ensemble's log-log plots and
// histograms (ensemble_plots.hpp) as PNGs, with the snapshot pictures' font,
// colours and colour maps.
//
// Design note. A plot is built into a DrawList on the CPU, like a snapshot
// (draw_list.hpp), and the Renderer only submits it: the axes, grid and bars are
// rectangles, markers are strokes of no length (dots), lines and whiskers are
// strokes, all clipped to the plot area here, and text is glyph quads. Everything that decides where a value
// lands is plot_frame(), which the tests use to find a marker's pixel. The font
// has ASCII, Latin-1 and the Greek nu, so labels spell "beta" and "psi".
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "render/draw_list.hpp"
#include "render/font.hpp"

namespace granular::render {

struct PlotSeries {
  enum class Kind { Markers, Line, Dashed, Bars };
  Kind kind = Kind::Markers;
  std::string label;  // in the legend; "" keeps it out
  Rgb8 colour{230, 230, 235};
  std::vector<double> x, y;
  // Markers: a whisker from low[i] to high[i] at x[i] (empty: none; NaN: none there).
  std::vector<double> low, high;
  double bar_width = 0.0;  // Bars: in x units, centred on x, from 0 to y
  double radius = 4.0;     // Markers: pixels at font scale 1
};

struct PlotAxis {
  std::string label;
  bool log = false;
  double lo = NAN, hi = NAN;  // NaN: from the data (log: its values > 0 only)
  bool whole = false;         // a count: ticks at whole numbers only
};

struct PlotSpec {
  std::string title;
  PlotAxis x, y;
  std::vector<PlotSeries> series;
  std::vector<std::string> notes;  // lines under the x axis's label
};

// Where values land in a width x height picture: the plot area in pixels (y up)
// and the axes' ranges.
struct PlotFrame {
  PixelRect area;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_x = false, log_y = false;
  bool whole_x = false, whole_y = false;
  int font_scale = 1;
  int height = 0;  // the picture's
  std::vector<std::vector<int>> legend_rows;  // indices of the labelled series, a row each line
  // NaN for a value a log axis cannot show (<= 0).
  std::array<double, 2> to_pixel(double x, double y) const;
};
PlotFrame plot_frame(const PlotSpec& spec, int width, int height);

// The draw list of a plot; the font is the renderer's at font_scale_for(width, height).
DrawList build_plot(const PlotSpec& spec, const Style& style, int width, int height, const FontAtlas& font);

}  // namespace granular::render
