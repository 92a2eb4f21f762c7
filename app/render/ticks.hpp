// Axis ticks for the colour bar's labels and the plots: a "nice" step (1, 2 or 5
// times a power of ten) and labels with as many decimals as the step needs.
#pragma once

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
// The ticks of a logarithmic axis over [lo, hi] (both > 0): the powers of ten,
// and 2 and 5 times them too when the range spans less than three decades.
std::vector<double> log_ticks(double lo, double hi);
// A label for a log tick: "1e-3", "2e-3", "0.1", "1", "10", "1e5".
std::string log_tick_label(double v);

}  // namespace granular::render
