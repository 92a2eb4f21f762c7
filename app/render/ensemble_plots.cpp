#include "render/ensemble_plots.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

#include "render/colormap.hpp"
#include "render/headless.hpp"
#include "render/plot_draw_list.hpp"
#include "render/png_io.hpp"

namespace granular::render {
namespace {

constexpr Rgb8 kGuideHalf{175, 175, 185};
constexpr Rgb8 kGuideOne{214, 86, 72};

// Size i of n in the colour map's bright part (the background is dark).
Rgb8 size_colour(std::size_t i, std::size_t n) {
  const double t = n < 2 ? 0.62 : 0.4 + 0.55 * static_cast<double>(i) / static_cast<double>(n - 1);
  return colormap("viridis").at(t);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

std::vector<const MemberResult*> of_size(const std::vector<MemberResult>& members, int n) {
  std::vector<const MemberResult*> out;
  for (const MemberResult& r : members)
    if (r.grains == n) out.push_back(&r);
  return out;
}

// What compression above nu_J adds, y(member) against dnu, for every size.
EnsemblePlot excess_plot(const std::vector<MemberResult>& members, const std::vector<EnsembleSummary>& sizes,
                         const std::function<PowerSeries(const MemberResult&)>& series,
                         const std::function<const PooledFit&(const EnsembleSummary&)>& fit, const char* file,
                         const char* quantity, const char* exponent, const char* caption,
                         const char* none = "at or below 0 (nothing added yet)") {
  EnsemblePlot p;
  p.file = file;
  p.caption = caption;
  p.spec.title = fmt::format("{} against ν - ν_J, each seed from its own ν_J", quantity);
  p.spec.x = {"ν - ν_J", true};
  p.spec.y = {quantity, true};
  int left_out = 0;
  double anchor_x = NAN, anchor_y = NAN, x_min = NAN, x_max = NAN;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const EnsembleSummary& e = sizes[si];
    const auto same = of_size(members, e.grains);
    if (same.empty()) continue;
    std::vector<PowerSeries> each;  // every member's series, made once
    for (const MemberResult* r : same) each.push_back(series(*r));
    const PowerSeries& first = each.front();
    PlotSeries m;
    m.kind = PlotSeries::Kind::Markers;
    m.colour = size_colour(si, sizes.size());
    m.label = fmt::format("N = {}: mean of {} seeds, 16-84 %", e.grains, same.size());
    for (std::size_t i = 0; i < first.x.size(); ++i) {
      std::vector<double> ys;
      for (const PowerSeries& s : each)
        if (i < s.y.size() && std::isfinite(s.y[i])) ys.push_back(s.y[i]);
      const double mu = mean(ys);
      if (!(mu > 0)) {
        ++left_out;
        continue;
      }
      m.x.push_back(first.x[i]);
      m.y.push_back(mu);
      m.low.push_back(percentile(ys, 16));
      m.high.push_back(percentile(ys, 84));
    }
    if (!m.x.empty()) {
      x_min = std::isnan(x_min) ? m.x.front() : std::min(x_min, m.x.front());
      x_max = std::isnan(x_max) ? m.x.back() : std::max(x_max, m.x.back());
      if (std::isnan(anchor_x)) anchor_x = m.x[m.x.size() / 2], anchor_y = m.y[m.y.size() / 2];
    }
    const PooledFit& f = fit(e);
    p.spec.series.push_back(std::move(m));
    if (f.fit.ok && !p.spec.series.back().x.empty()) {
      PlotSeries l;
      l.kind = PlotSeries::Kind::Line;
      l.colour = size_colour(si, sizes.size());
      l.label = fmt::format("fit: {} = {:.3f} +- {:.3f}", exponent, f.fit.exponent, f.exponent_err);
      for (double x : {p.spec.series.back().x.front(), p.spec.series.back().x.back()})
        l.x.push_back(x), l.y.push_back(f.fit.prefactor * std::pow(x, f.fit.exponent));
      p.spec.series.push_back(std::move(l));
    }
  }
  if (std::isfinite(anchor_x)) {
    for (const auto& [slope, colour, name] : {std::tuple{0.5, kGuideHalf, "slope 1/2"}, std::tuple{1.0, kGuideOne, "slope 1"}}) {
      PlotSeries g;
      g.kind = PlotSeries::Kind::Dashed;
      g.colour = colour;
      g.label = name;
      for (double x : {x_min, x_max}) g.x.push_back(x), g.y.push_back(anchor_y * std::pow(x / anchor_x, slope));
      p.spec.series.push_back(std::move(g));
    }
  }
  if (left_out > 0)
    p.spec.notes.push_back(fmt::format("{} mean(s) {} have no logarithm and are not drawn", left_out, none));
  return p;
}

EnsemblePlot histogram(const std::vector<MemberResult>& members, const std::vector<EnsembleSummary>& sizes) {
  EnsemblePlot p;
  p.file = "nu_j_histogram.png";
  p.caption = "The jamming points of the seeds";
  p.spec.title = "ν_J over the seeds";
  p.spec.x = {"ν_J", false};
  p.spec.y = {"seeds", false};
  p.spec.y.whole = true;
  double lo = INFINITY, hi = -INFINITY;
  for (const MemberResult& r : members)
    if (std::isfinite(r.nu_j)) lo = std::min(lo, r.nu_j), hi = std::max(hi, r.nu_j);
  if (!(lo <= hi)) return p;
  std::size_t most = 1;
  for (const EnsembleSummary& e : sizes) most = std::max(most, of_size(members, e.grains).size());
  const int bins = std::clamp(static_cast<int>(std::ceil(std::sqrt(static_cast<double>(most)))) + 2, 5, 30);
  const double width = hi > lo ? (hi - lo) / bins : 1e-3;
  if (hi == lo) lo -= 0.5 * width * bins;
  const double gap = sizes.size() > 1 ? 0.1 : 0.0;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const auto same = of_size(members, sizes[si].grains);
    PlotSeries b;
    b.kind = PlotSeries::Kind::Bars;
    b.colour = size_colour(si, sizes.size());
    b.label = fmt::format("N = {}: {} seeds, ν_J = {:.4f} +- {:.4f}", sizes[si].grains, same.size(),
                          sizes[si].nu_j_mean, sizes[si].nu_j_sd);
    const double share = (1.0 - gap) / static_cast<double>(sizes.size());
    b.bar_width = width * share;
    std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
    for (const MemberResult* r : same) {
      if (!std::isfinite(r->nu_j)) continue;
      const int k = std::clamp(static_cast<int>(std::floor((r->nu_j - lo) / width)), 0, bins - 1);
      counts[static_cast<std::size_t>(k)] += 1;
    }
    for (int k = 0; k < bins; ++k) {
      b.x.push_back(lo + width * (k + 0.5 * gap + share * (static_cast<double>(si) + 0.5)));
      b.y.push_back(counts[static_cast<std::size_t>(k)]);
    }
    p.spec.series.push_back(std::move(b));
  }
  p.spec.x.lo = lo - 0.5 * width, p.spec.x.hi = lo + (bins + 0.5) * width;
  p.spec.notes.push_back(fmt::format("bins {:.2g} wide", width));
  return p;
}

// Quantity q's colour for size i of n: a hue per quantity, lighter as N grows.
Rgb8 shade(int q, std::size_t i, std::size_t n) {
  static constexpr Rgb8 dark[3] = {{60, 150, 90}, {200, 110, 40}, {120, 90, 190}};
  static constexpr Rgb8 light[3] = {{150, 235, 150}, {255, 200, 120}, {205, 175, 255}};
  const double t = n < 2 ? 0.6 : static_cast<double>(i) / static_cast<double>(n - 1);
  const auto mix = [t](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + t * (static_cast<double>(b) - a)));
  };
  const Rgb8 d = dark[q], l = light[q];
  return {mix(d.r, l.r), mix(d.g, l.g), mix(d.b, l.b)};
}

// The members' mean at each dnu with the 16-84 % whisker; a mean <= 0 has no
// logarithm and is counted instead.
PlotSeries mean_markers(const std::vector<PowerSeries>& each, int& left_out) {
  PlotSeries m;
  m.kind = PlotSeries::Kind::Markers;
  if (each.empty()) return m;
  for (std::size_t i = 0; i < each.front().x.size(); ++i) {
    std::vector<double> ys;
    for (const PowerSeries& s : each)
      if (i < s.y.size() && std::isfinite(s.y[i])) ys.push_back(s.y[i]);
    const double mu = mean(ys);
    if (!(mu > 0)) {
      ++left_out;
      continue;
    }
    m.x.push_back(each.front().x[i]);
    m.y.push_back(mu);
    m.low.push_back(percentile(ys, 16));
    m.high.push_back(percentile(ys, 84));
  }
  return m;
}

// G, B and G / B against dnu (walls: the wall's shear and normal stiffness).
EnsemblePlot moduli_plot(const std::vector<MemberResult>& members, const std::vector<EnsembleSummary>& sizes) {
  EnsemblePlot p;
  p.file = "moduli.png";
  const bool periodic = sizes.empty() || sizes.front().periodic;
  const char* g_name = periodic ? "G" : "k_shear";
  const char* b_name = periodic ? "B" : "k_normal";
  p.caption = periodic ? "The shear modulus G (averaged over the directions of shear), the bulk modulus B and G/B "
                         "against ν - ν_J (O'Hern et al. 2003: G ~ (ν - ν_J)^(1/2), B ~ const)"
                       : "The wall's shear and normal stiffness per unit length (k_shear, k_normal) and their ratio "
                         "against ν - ν_J";
  p.spec.title = periodic ? "G, B and G/B against ν - ν_J, each seed from its own ν_J"
                          : "wall stiffnesses against ν - ν_J, each seed from its own ν_J";
  p.spec.x = {"ν - ν_J", true};
  p.spec.y = {periodic ? "modulus (k_n / area)" : "stiffness per unit length (k_n / d)", true};
  int left_out = 0;
  double x_min = NAN, x_max = NAN, g_anchor_x = NAN, g_anchor_y = NAN, b_anchor = NAN;
  std::vector<std::string> fits;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const EnsembleSummary& e = sizes[si];
    const auto same = of_size(members, e.grains);
    if (same.empty()) continue;
    const std::function<PowerSeries(const MemberResult&)> quantities[3] = {shear_series, compression_series,
                                                                           shear_ratio_series};
    const char* names[3] = {g_name, b_name, periodic ? "G/B" : "k_shear/k_normal"};
    for (int q = 0; q < 3; ++q) {
      std::vector<PowerSeries> each;
      for (const MemberResult* r : same) each.push_back(quantities[q](*r));
      PlotSeries m = mean_markers(each, left_out);
      m.colour = shade(q, si, sizes.size());
      m.label = fmt::format("{}, N = {}", names[q], e.grains);
      if (!m.x.empty()) {
        x_min = std::isnan(x_min) ? m.x.front() : std::min(x_min, m.x.front());
        x_max = std::isnan(x_max) ? m.x.back() : std::max(x_max, m.x.back());
        if (q == 0 && std::isnan(g_anchor_x)) g_anchor_x = m.x[m.x.size() / 2], g_anchor_y = m.y[m.y.size() / 2];
        if (q == 1 && std::isnan(b_anchor)) b_anchor = m.y[m.y.size() / 2];
      }
      if (q == 0 && e.shear.fit.ok && !m.x.empty()) {
        PlotSeries l;
        l.kind = PlotSeries::Kind::Line;
        l.colour = m.colour;
        for (double x : {m.x.front(), m.x.back()})
          l.x.push_back(x), l.y.push_back(e.shear.fit.prefactor * std::pow(x, e.shear.fit.exponent));
        p.spec.series.push_back(std::move(m));
        p.spec.series.push_back(std::move(l));
        fits.push_back(fmt::format("{:.3f} +- {:.3f} (N = {})", e.shear.fit.exponent, e.shear.exponent_err, e.grains));
      } else {
        p.spec.series.push_back(std::move(m));
      }
    }
  }
  if (std::isfinite(g_anchor_x)) {
    PlotSeries half;
    half.kind = PlotSeries::Kind::Dashed;
    half.colour = kGuideHalf;
    half.label = "slope 1/2";
    for (double x : {x_min, x_max}) half.x.push_back(x), half.y.push_back(g_anchor_y * std::sqrt(x / g_anchor_x));
    p.spec.series.push_back(std::move(half));
  }
  if (std::isfinite(b_anchor)) {
    PlotSeries flat;
    flat.kind = PlotSeries::Kind::Dashed;
    flat.colour = kGuideOne;
    flat.label = "slope 0";
    flat.x = {x_min, x_max};
    flat.y = {b_anchor, b_anchor};
    p.spec.series.push_back(std::move(flat));
  }
  p.spec.notes.push_back("markers: the mean over the seeds, whiskers over the middle 68 % (16th to 84th percentile)");
  std::string fit_note = fmt::format("lines: {} ~ (ν - ν_J)^gamma fitted to the means, gamma", g_name);
  for (std::size_t k = 0; k < fits.size(); ++k) fit_note += (k ? ", " : " ") + fits[k];
  p.spec.notes.push_back(fit_note);
  long long negative = 0, states = 0;
  for (const EnsembleSummary& e : sizes) negative += e.shear_negative, states += e.states;
  if (negative > 0)
    p.spec.notes.push_back(fmt::format("{} of {} states have {} < 0 (kept in the means, never clipped)", negative,
                                       states, g_name));
  if (left_out > 0)
    p.spec.notes.push_back(fmt::format("{} mean(s) at or below 0 have no logarithm and are not drawn", left_out));
  return p;
}

// omega* against dnu: of the pooled D(omega) (the summary's, with its fit), and
// the mean of the seeds' own where resolved (smaller, with their spread).
EnsemblePlot omega_star_plot(const std::vector<MemberResult>& members, const std::vector<EnsembleSummary>& sizes) {
  EnsemblePlot p;
  p.file = "omega_star.png";
  p.caption = "The crossover frequency omega* against ν - ν_J: of D(omega) added up over the seeds (large markers, "
              "fitted) and the mean of the seeds' own where resolved (small; Silbert, Liu & Nagel 2005: omega* ~ "
              "(ν - ν_J)^(1/2))";
  p.spec.title = "omega* against ν - ν_J, each seed from its own ν_J";
  p.spec.x = {"ν - ν_J", true};
  p.spec.y = {"omega* (1 / t0)", true};
  double anchor_x = NAN, anchor_y = NAN, x_min = NAN, x_max = NAN;
  int left_out = 0, unresolved = 0;
  for (std::size_t si = 0; si < sizes.size(); ++si) {
    const EnsembleSummary& e = sizes[si];
    PlotSeries pooled;
    pooled.kind = PlotSeries::Kind::Markers;
    pooled.colour = size_colour(si, sizes.size());
    pooled.label = fmt::format("N = {}: of the pooled D(omega)", e.grains);
    pooled.radius = 5.0;
    for (std::size_t k = 0; k < e.omega_star_pooled.x.size(); ++k) {
      if (!(e.omega_star_pooled.y[k] > 0)) {
        ++unresolved;
        continue;
      }
      pooled.x.push_back(e.omega_star_pooled.x[k]), pooled.y.push_back(e.omega_star_pooled.y[k]);
    }
    std::vector<PowerSeries> each;
    for (const MemberResult* r : of_size(members, e.grains)) each.push_back(omega_star_series(*r));
    PlotSeries seeds = mean_markers(each, left_out);
    seeds.colour = pooled.colour;
    seeds.radius = 2.5;
    seeds.label = fmt::format("N = {}: seeds' mean", e.grains);
    for (const PlotSeries* m : {&pooled, &seeds})
      if (!m->x.empty()) {
        x_min = std::isnan(x_min) ? m->x.front() : std::min(x_min, m->x.front());
        x_max = std::isnan(x_max) ? m->x.back() : std::max(x_max, m->x.back());
      }
    if (std::isnan(anchor_x) && !pooled.x.empty())
      anchor_x = pooled.x[pooled.x.size() / 2], anchor_y = pooled.y[pooled.y.size() / 2];
    PlotSeries line;
    if (e.omega_star.fit.ok && !pooled.x.empty()) {
      line.kind = PlotSeries::Kind::Line;
      line.colour = pooled.colour;
      line.label = fmt::format("fit: x = {:.3f} +- {:.3f}", e.omega_star.fit.exponent, e.omega_star.exponent_err);
      for (double x : {pooled.x.front(), pooled.x.back()})
        line.x.push_back(x), line.y.push_back(e.omega_star.fit.prefactor * std::pow(x, e.omega_star.fit.exponent));
    }
    p.spec.series.push_back(std::move(pooled));
    if (!line.x.empty()) p.spec.series.push_back(std::move(line));
    p.spec.series.push_back(std::move(seeds));
  }
  if (std::isfinite(anchor_x)) {
    PlotSeries g;
    g.kind = PlotSeries::Kind::Dashed;
    g.colour = kGuideHalf;
    g.label = "slope 1/2";
    for (double x : {x_min, x_max}) g.x.push_back(x), g.y.push_back(anchor_y * std::sqrt(x / anchor_x));
    p.spec.series.push_back(std::move(g));
  }
  p.spec.notes.push_back("omega* is unresolved where D(omega) is on its plateau from the lowest mode up (omega* at or "
                         "below that mode): left out");
  if (unresolved + left_out > 0)
    p.spec.notes.push_back(fmt::format("not drawn: {} pooled value(s) and {} seeds' mean(s) unresolved", unresolved,
                                       left_out));
  return p;
}

// D(omega) of the largest size, the seeds' modes added up at each dnu, with
// each dnu's omega* of that D (dashed).
EnsemblePlot dos_plot(const std::vector<MemberResult>& members, const std::vector<EnsembleSummary>& sizes) {
  EnsemblePlot p;
  p.file = "dos.png";
  p.caption = "The vibrational density of states D(omega) of the largest size at each ν - ν_J, the seeds' modes "
              "added up, and its omega* (dashed; Silbert, Liu & Nagel 2005: the plateau ends at omega* ~ "
              "(ν - ν_J)^(1/2))";
  p.spec.x = {"omega (1 / t0)", true};
  p.spec.y = {"D(omega)", true};
  if (sizes.empty()) return p;
  const EnsembleSummary& e = sizes.back();
  const auto same = of_size(members, e.grains);
  p.spec.title = fmt::format("D(omega) of N = {}, {} seeds pooled, at each ν - ν_J", e.grains, same.size());
  if (same.empty()) return p;
  const std::size_t points = same.front()->above.size();
  double d_lo = INFINITY, d_hi = 0.0;
  std::vector<std::pair<double, Rgb8>> stars;
  for (std::size_t k = 0; k < points; ++k) {
    std::vector<const ModeCounts*> counts;
    for (const MemberResult* r : same)
      if (k < r->above.size()) counts.push_back(&r->above[k].modes);
    const DensityOfStates d = pooled_density_of_states(counts);
    PlotSeries l;
    l.kind = PlotSeries::Kind::Line;
    l.colour = colormap("viridis").at(points < 2 ? 0.6 : 0.25 + 0.7 * static_cast<double>(k) / (points - 1));
    l.label = fmt::format("{:.3g}", same.front()->above[k].dnu);
    for (std::size_t b = 0; b < d.density.size(); ++b)
      if (d.count[b] > 0) {
        l.x.push_back(d.centre[b]), l.y.push_back(d.density[b]);
        d_lo = std::min(d_lo, d.density[b]), d_hi = std::max(d_hi, d.density[b]);
      }
    if (k < e.omega_star_pooled.y.size() && e.omega_star_pooled.y[k] > 0)
      stars.emplace_back(e.omega_star_pooled.y[k], l.colour);
    p.spec.series.push_back(std::move(l));
  }
  for (const auto& [w, colour] : stars) {
    if (!(d_hi > 0)) break;
    PlotSeries v;
    v.kind = PlotSeries::Kind::Dashed;
    v.colour = colour;
    v.x = {w, w};
    v.y = {d_lo, d_hi};
    p.spec.series.push_back(std::move(v));
  }
  p.spec.notes.push_back("legend: ν - ν_J; the fraction of the modes per unit omega on log-spaced bins (8 a decade)");
  if (e.omega_star.fit.ok)
    p.spec.notes.push_back(fmt::format("omega* ~ (ν - ν_J)^{:.3f} +- {:.3f} (dashed: omega* of each curve, where resolved)",
                                       e.omega_star.fit.exponent, e.omega_star.exponent_err));
  return p;
}

std::vector<EnsemblePlot> size_plots(const std::vector<EnsembleSummary>& sizes) {
  EnsemblePlot mean_plot, width_plot;
  mean_plot.file = "nu_j_vs_n.png";
  mean_plot.caption = "The jamming point's mean (whiskers: +- one standard deviation over the seeds) against N";
  mean_plot.spec.title = "ν_J against the number of grains";
  mean_plot.spec.x = {"N", true};
  mean_plot.spec.y = {"ν_J", false};
  width_plot.file = "nu_j_width_vs_n.png";
  width_plot.caption = "The width of the jamming-point distribution against N";
  width_plot.spec.title = "the width of ν_J (sd over the seeds) against N";
  width_plot.spec.x = {"N", true};
  width_plot.spec.y = {"sd of ν_J", true};
  PlotSeries m, w;
  m.kind = w.kind = PlotSeries::Kind::Markers;
  m.colour = w.colour = size_colour(0, 1);
  m.label = "mean +- sd";
  w.label = "sd over the seeds";
  for (const EnsembleSummary& e : sizes) {
    m.x.push_back(e.grains), m.y.push_back(e.nu_j_mean);
    m.low.push_back(e.nu_j_mean - e.nu_j_sd), m.high.push_back(e.nu_j_mean + e.nu_j_sd);
    if (e.nu_j_sd > 0) w.x.push_back(e.grains), w.y.push_back(e.nu_j_sd);
  }
  mean_plot.spec.series.push_back(m);
  if (!w.x.empty()) {
    PlotSeries g;
    g.kind = PlotSeries::Kind::Dashed;
    g.colour = kGuideHalf;
    g.label = "slope -1/2";
    for (double x : {w.x.front(), w.x.back()}) g.x.push_back(x), g.y.push_back(w.y.front() * std::sqrt(w.x.front() / x));
    width_plot.spec.series.push_back(w);
    width_plot.spec.series.push_back(g);
  }
  return {mean_plot, width_plot};
}

}  // namespace

std::vector<std::string> ensemble_plot_files() {
  return {"z_excess.png",   "isostatic_excess.png", "pressure.png", "nu_j_histogram.png",
          "nu_j_vs_n.png", "nu_j_width_vs_n.png", "moduli.png",  "omega_star.png",
          "dos.png"};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

std::vector<EnsemblePlot> ensemble_plots(const std::vector<MemberResult>& members,
                                         const std::vector<EnsembleSummary>& sizes) {
  std::vector<EnsemblePlot> plots;
  plots.push_back(excess_plot(
      members, sizes, beta_series, [](const EnsembleSummary& e) -> const PooledFit& { return e.beta; },
      "z_excess.png", "Z_rf - Z_c", "beta",
      "Contacts gained by compression above the jamming point, Z_rf - Z_c against ν - ν_J"));
  plots.push_back(excess_plot(
      members, sizes, excess_series, [](const EnsembleSummary& e) -> const PooledFit& { return e.beta_iso; },
      "isostatic_excess.png", "contacts above isostatic", "beta_iso",
      "Contacts above the isostatic count against ν - ν_J (O'Hern et al.'s Z - Z_c ~ (ν - ν_J)^(1/2))"));
  plots.push_back(excess_plot(
      members, sizes, psi_series, [](const EnsembleSummary& e) -> const PooledFit& { return e.psi; },
      "pressure.png", "P - P_J", "psi", "Pressure gained by compression above the jamming point, P - P_J against ν - ν_J"));
  plots.push_back(histogram(members, sizes));
  if (sizes.size() > 1)
    for (EnsemblePlot& p : size_plots(sizes)) plots.push_back(std::move(p));
  plots.push_back(moduli_plot(members, sizes));
  plots.push_back(omega_star_plot(members, sizes));
  plots.push_back(dos_plot(members, sizes));
  return plots;
}

void write_ensemble_plots(const std::string& dir, const std::vector<EnsemblePlot>& plots, int width, int height) {
  Headless h(width, height);
  write_ensemble_plots(dir, plots, h);
}

void write_ensemble_plots(const std::string& dir, const std::vector<EnsemblePlot>& plots, Headless& h) {
  const int width = h.width(), height = h.height();
  const FontAtlas& font = h.renderer().font(font_scale_for(width, height));
  for (const EnsemblePlot& p : plots) {
    const DrawList list = build_plot(p.spec, h.renderer().style(), width, height, font);
    write_png((std::filesystem::path(dir) / p.file).string(), h.render(list));
  }
}

}  // namespace granular::render
