// Axis ticks for the colour bar's labels and the plots: a "nice" step (1, 2 or 5
// times a power of ten) and labels with as many decimals as the step needs.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace granular::render {

// Nice tick step for a span of `span`: 1, 2 or 5 times a power of ten, about
// `target` ticks. The one 1-2-5 rule: the headless plots, the colour bar and the
// GUI's plots all take their ticks from here.
double tick_step(double span, int target = 5);
// v as a tick label at spacing `step` ("0", "0.25", "1.2e+03").
std::string tick_label(double v, double step);

// The ticks of a linear axis over [lo, hi]: multiples of tick_step(hi - lo, target).
std::vector<double> linear_ticks(double lo, double hi, int target = 5);
// A label for a log tick: "1e-3", "2e-3", "0.1", "1", "10", "1e5".
std::string log_tick_label(double v);

// Room for an axis's labels: its length in pixels, a label's length along it
// (its width on a horizontal axis, a line's height on a vertical one), the
// least gap between two labels, and how far a label may stand past each end.
struct AxisRoom {
  double length = 0;
  std::function<double(const std::string&)> extent;
  double gap = 0;
  double overhang_lo = 0, overhang_hi = 0;
};

struct AxisTick {
  double value = 0;
  double at = 0;          // pixels from the axis's low end
  std::string label;      // empty: a tick without a label
  double label_from = 0;  // the label's box along the axis: [label_from, label_from + extent(label))
};

// The one rule for the ticks of every plot, the GUI's and the headless ones'.
// Linear: multiples of tick_step, as many as fit (5 down to 2 steps). Log: a tick
// at every decade, and 2 and 5 times them between when all their labels fit;
// else every decade's tick with the labels of every k-th; an axis with less than
// two decades' ticks takes linear ones (placed logarithmically). A label is
// centred on its tick, moved inside the room at the ends; no two labels overlap
// (one that would is left off, its tick kept). whole: a count's axis, whole numbers only.
std::vector<AxisTick> axis_ticks(double lo, double hi, bool log, const AxisRoom& room, bool whole = false);

// Places the labels of ticks whose `at` is set: centred, moved inside the room;
// a label that would overlap the one before it is emptied. True if none was.
bool place_labels(std::vector<AxisTick>& ticks, const AxisRoom& room);

}  // namespace granular::render
