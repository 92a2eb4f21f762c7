// The one plot layout: a PlotSpec placed in a frame of given pixel size, as
// boxes and as the primitives a painter draws (plot.hpp says why one).
//
// Design note. Everything is in pixels from the frame's top left, y down (the
// GUI's screen; the PNG painter flips it). What differs between the painters is
// handed in, the PlotLook: the font's metrics (ImGui's font in the GUI, the PNG
// font at its scale), the pens and the colours; the rules are the same. From
// the top down a plot is: its title; the legend, right-aligned (on the y axis
// title's line when it fits there, in rows above it when not); a line per
// marker's label; the data; the x ticks' labels, the x axis title, the notes.
// The y ticks' labels take the width they need at the left. Ticks come from the
// one tick rule (ticks.hpp); lines are clipped to the data here and dashes cut,
// so a painter draws nothing but solid pieces.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "render/plot.hpp"

namespace granular::render {

// What the painter's font and pens are; sizes in pixels.
struct PlotLook {
  double line_height = 13;  // one line of text
  double row_gap = 0;       // between stacked lines of text (title, legend rows, notes)
  std::function<double(std::string_view)> text_width;
  double margin = 0;       // kept free at the frame's edges
  double pen = 1;          // frame, grid, ticks, whiskers
  double data_pen = 1.5;   // the series' lines
  double point_scale = 1;  // a series' radius is at a 13 px font: times this
  Rgb8 area{20, 20, 24}, grid{60, 60, 70}, axis{120, 120, 132}, text{175, 175, 185};
};

struct PlotBox {
  double x = 0, y = 0, w = 0, h = 0;  // top left, size
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

struct PlotRect {
  PlotBox box;
  Rgb8 colour;
};
struct PlotPolyline {
  std::vector<std::array<double, 2>> points;
  double width;  // pixels across
  Rgb8 colour;
};
struct PlotDot {
  double x, y, radius;
  Rgb8 colour;
};
struct PlotRing {
  double x, y, radius, width;
  Rgb8 colour;
};
struct PlotText {
  std::string text;
  PlotBox box;  // at box.x, box.y; w by PlotLook::text_width, h a line
  Rgb8 colour;
};
using PlotPrimitive = std::variant<PlotRect, PlotPolyline, PlotDot, PlotRing, PlotText>;

// Where values land: the data area and the axes' ranges.
struct PlotFrame {
  PlotBox area;
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;
  bool log_x = false, log_y = false;
  // NaN for a value a log axis cannot show (<= 0).
  std::array<double, 2> to_pixel(double x, double y) const;
};

struct PlotLayout {
  double width = 0, height = 0;
  PlotFrame frame;
  bool empty = false;  // no series has a point to show
  // The text boxes by role (the GUI's tests read them; the unit tests check them).
  std::vector<PlotText> x_labels, y_labels, marker_labels, legend, titles;
  std::vector<PlotPrimitive> primitives;  // in drawing order
};

PlotLayout lay_out_plot(const PlotSpec& spec, double width, double height, const PlotLook& look);

// A painter draws the primitives and nothing else; paint() hands them over in order.
class PlotPainter {
 public:
  virtual ~PlotPainter() = default;
  virtual void rect(const PlotRect&) = 0;
  virtual void polyline(const PlotPolyline&) = 0;
  virtual void dot(const PlotDot&) = 0;
  virtual void ring(const PlotRing&) = 0;
  virtual void text(const PlotText&) = 0;
};
void paint(const PlotLayout& layout, PlotPainter& painter);

}  // namespace granular::render
