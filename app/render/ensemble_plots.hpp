// The plots of an ensemble (granular ensemble, ensemble.hpp): what compression
// above nu_J adds to Z_rf, the contacts above the isostatic count, and P on
// log-log axes, the histogram of nu_J, with several sizes nu_J's mean and width
// against N, and the mechanics: G, B and G/B (moduli.png, a hue per quantity,
// lighter as N grows; guides of slope 1/2 and 0), omega* against dnu, and the
// largest size's D(omega) at each dnu, the seeds' modes added up (dos.png).
//
// Design note. Every member shares the ensemble's dnu series, so at each dnu the
// plot shows the mean over the seeds (a marker) and their spread (a whisker over
// the middle 68 %: the 16th to 84th percentile, which a log axis can show where
// mean +- sd would go below zero). The line is the pooled fit of the summary
// (the exponent the tables give), over the series' range; the dashed guides
// have slopes 1/2 and 1 (O'Hern et al. 2003: Z - Z_c ~ dnu^(1/2), P ~ dnu for
// harmonic springs) and pass through the first size's middle mean. A mean at or
// below zero (no contact gained yet) has no logarithm; it is left out and the
// plot's note counts it. The specs are built without GL (tested alone); the PNGs
// are drawn headless.
#pragma once

#include <string>
#include <vector>

#include "granular/ensemble.hpp"
#include "render/plot.hpp"

namespace granular::render {

struct EnsemblePlot {
  std::string file;  // "z_excess.png", ...
  std::string caption;
  PlotSpec spec;
};

// The plots of complete members (every size's members, in any order) and the
// sizes' summaries (one per size, in the order the tables list them).
std::vector<EnsemblePlot> ensemble_plots(const std::vector<MemberResult>& members,
                                         const std::vector<EnsembleSummary>& sizes);

// Every file ensemble_plots() can make, in its order (the GUI shows those there are).
std::vector<std::string> ensemble_plot_files();

// The p-th percentile (0-100) of v by linear interpolation between order statistics.
double percentile(std::vector<double> v, double p);

// Draws each plot headless into dir/file, width x height. Throws GraphicsError
// (no OSMesa) or Error(Output) (a file that cannot be written).
inline constexpr int kEnsemblePlotWidth = 960, kEnsemblePlotHeight = 640;
void write_ensemble_plots(const std::string& dir, const std::vector<EnsemblePlot>& plots,
                          int width = kEnsemblePlotWidth, int height = kEnsemblePlotHeight);
class Headless;
// The same into a target made beforehand (current in the calling thread).
void write_ensemble_plots(const std::string& dir, const std::vector<EnsemblePlot>& plots, Headless& h);

}  // namespace granular::render
