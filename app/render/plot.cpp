#include "render/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "render/painter.hpp"
#include "render/ticks.hpp"

namespace granular::render {
namespace {

constexpr double kAdvance = 7.0;  // ProggyClean is monospaced: 7 px per character at 13 px

double chars(const std::string& s) { return static_cast<double>(decode_utf8(s).size()); }

bool shown(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// The axis's range from its values, or the spec's where given.
void range(const PlotAxis& axis, const std::vector<double>& values, bool bars_from_zero, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (shown(v, axis.log)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (bars_from_zero && !axis.log) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  if (!(lo <= hi)) lo = axis.log ? 1.0 : 0.0, hi = axis.log ? 10.0 : 1.0;
  if (axis.log) {
    if (hi / lo < 1.0001) lo /= 2, hi *= 2;
    const double pad = 0.06 * std::log10(hi / lo);
    lo /= std::pow(10.0, pad), hi *= std::pow(10.0, pad);
  } else {
    if (hi - lo <= 1e-12 * std::max(1.0, std::abs(hi))) {
      const double d = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
      lo -= d, hi += d;
    }
    const double pad = 0.05 * (hi - lo);
    if (!(bars_from_zero && lo == 0)) lo -= pad;
    hi += pad;
  }
  if (std::isfinite(axis.lo)) lo = axis.lo;
  if (std::isfinite(axis.hi)) hi = axis.hi;
}

// An axis's ticks by the one rule (ticks.hpp) in the room the frame gives: y
// labels a line tall, kept within the area's height (clear of the x labels
// below it); x labels as wide as their characters, free to stand out to the
// picture's margins.
std::vector<AxisTick> frame_ticks(const PlotFrame& f, bool y, double width) {
  const double k = f.font_scale, adv = kAdvance * k;
  const double m = std::max(6.0, std::round(0.03 * std::min<double>(width, f.height)));
  AxisRoom room;
  if (y) {
    room.length = f.area.height();
    room.extent = [k](const std::string&) { return 13.0 * k; };
    room.gap = 2 * k;
    return axis_ticks(f.y_lo, f.y_hi, f.log_y, room, f.whole_y);
  }
  room.length = f.area.width();
  room.extent = [adv](const std::string& s) { return chars(s) * adv; };
  room.gap = 2 * adv;
  room.overhang_lo = std::max(0.0, f.area.x0 - m);
  room.overhang_hi = std::max(0.0, width - m - f.area.x1);
  return axis_ticks(f.x_lo, f.x_hi, f.log_x, room, f.whole_x);
}

// Liang-Barsky: the part of the segment inside r; false when none.
bool clip(const PixelRect& r, double& x0, double& y0, double& x1, double& y1) {
  double t0 = 0, t1 = 1;
  const double dx = x1 - x0, dy = y1 - y0;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {x0 - r.x0, r.x1 - x0, y0 - r.y0, r.y1 - y0};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return false;
    } else {
      const double t = q[i] / p[i];
      if (p[i] < 0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
    }
  }
  if (t0 > t1) return false;
  const double ax = x0 + t0 * dx, ay = y0 + t0 * dy;
  x1 = x0 + t1 * dx, y1 = y0 + t1 * dy;
  x0 = ax, y0 = ay;
  return true;
}

}  // namespace

std::array<double, 2> PlotFrame::to_pixel(double x, double y) const {
  auto t = [](double v, double lo, double hi, bool log) {
    if (log) return v > 0 ? std::log10(v / lo) / std::log10(hi / lo) : NAN;
    return (v - lo) / (hi - lo);
  };
  return {area.x0 + t(x, x_lo, x_hi, log_x) * area.width(), area.y0 + t(y, y_lo, y_hi, log_y) * area.height()};
}

PlotFrame plot_frame(const PlotSpec& spec, int width, int height) {
  PlotFrame f;
  f.log_x = spec.x.log, f.log_y = spec.y.log;
  f.whole_x = spec.x.whole, f.whole_y = spec.y.whole;
  f.font_scale = font_scale_for(width, height);
  const double k = f.font_scale, line = std::round(13.0 * k * 1.3), adv = kAdvance * k;
  const double w = width, h = height, m = std::max(6.0, std::round(0.03 * std::min(w, h)));

  std::vector<double> xs, ys;
  bool bars = false;
  for (const PlotSeries& s : spec.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      xs.push_back(s.x[i]);
      if (s.kind == PlotSeries::Kind::Bars) xs.push_back(s.x[i] - 0.5 * s.bar_width), xs.push_back(s.x[i] + 0.5 * s.bar_width);
    }
    ys.insert(ys.end(), s.y.begin(), s.y.end());
    ys.insert(ys.end(), s.low.begin(), s.low.end());
    ys.insert(ys.end(), s.high.begin(), s.high.end());
    bars = bars || s.kind == PlotSeries::Kind::Bars;
  }
  range(spec.x, xs, false, f.x_lo, f.x_hi);
  range(spec.y, ys, bars, f.y_lo, f.y_hi);

  // The legend: as many labelled series a row as fit the width.
  double x = 0;
  for (int i = 0; i < static_cast<int>(spec.series.size()); ++i) {
    const std::string& text = spec.series[i].label;
    if (text.empty()) continue;
    const double item = 26 * k + chars(text) * adv + 18 * k;
    if (f.legend_rows.empty() || x + item > w - 2 * m) f.legend_rows.emplace_back(), x = 0;
    f.legend_rows.back().push_back(i);
    x += item;
  }
  double top = h - m;
  if (!spec.title.empty()) top -= line;
  top -= static_cast<double>(f.legend_rows.size()) * line;
  if (!spec.y.label.empty()) top -= line;
  const double bottom = m + static_cast<double>(spec.notes.size()) * line + (spec.x.label.empty() ? 0 : line) + line + 4 * k;
  f.height = height;
  f.area = {0, std::round(bottom), 1, std::round(top - 0.6 * line)};  // the height first: the y labels depend on it
  if (f.area.y1 <= f.area.y0 + 1) f.area.y1 = f.area.y0 + 1;
  double y_label_chars = 0;
  for (const AxisTick& t : frame_ticks(f, true, w)) y_label_chars = std::max(y_label_chars, chars(t.label));
  f.area.x0 = std::round(m + y_label_chars * adv + 8 * k);
  f.area.x1 = std::round(w - m - 3.5 * adv);
  if (f.area.x1 <= f.area.x0 + 1) f.area.x1 = f.area.x0 + 1;
  if (f.area.y1 <= f.area.y0 + 1) f.area.y1 = f.area.y0 + 1;
  return f;
}

DrawList build_plot(const PlotSpec& spec, const Style& st, int width, int height, const FontAtlas& font) {
  DrawList list;
  list.width = width, list.height = height;
  list.view = View{};  // the identity: world units are pixels
  list.pixel_to_ndc = {2.0f / width, 2.0f / height, -1.0f, -1.0f};
  list.world_to_ndc = list.pixel_to_ndc;
  list.scissor = {0, 0, width, height};
  list.colormap = "viridis";
  const PlotFrame f = plot_frame(spec, width, height);
  list.font_scale = f.font_scale;
  Painter paint{list, font};
  const double k = f.font_scale, line = std::round(13.0 * k * 1.3), adv = kAdvance * k;
  const double m = std::max(6.0, std::round(0.03 * std::min<double>(width, height)));
  const PixelRect& a = f.area;
  const Rgb8 grid{50, 51, 60};

  // The area, its grid at the ticks, and the bars (under everything else).
  paint.rect(list.background, a.x0, a.y0, a.x1, a.y1, st.cell);
  const std::vector<AxisTick> xt = frame_ticks(f, false, width), yt = frame_ticks(f, true, width);
  for (const AxisTick& t : xt) {
    const double px = std::round(a.x0 + t.at);
    paint.rect(list.background, px - 0.5 * k, a.y0, px + 0.5 * k, a.y1, grid);
  }
  for (const AxisTick& t : yt) {
    const double py = std::round(a.y0 + t.at);
    paint.rect(list.background, a.x0, py - 0.5 * k, a.x1, py + 0.5 * k, grid);
  }
  for (const PlotSeries& s : spec.series) {
    if (s.kind != PlotSeries::Kind::Bars) continue;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const auto p0 = f.to_pixel(s.x[i] - 0.5 * s.bar_width, f.log_y ? f.y_lo : 0.0);
      const auto p1 = f.to_pixel(s.x[i] + 0.5 * s.bar_width, s.y[i]);
      const double x0 = std::clamp(std::min(p0[0], p1[0]) + 0.5 * k, a.x0, a.x1);
      const double x1 = std::clamp(std::max(p0[0], p1[0]) - 0.5 * k, a.x0, a.x1);
      const double y0 = std::clamp(std::min(p0[1], p1[1]), a.y0, a.y1);
      const double y1 = std::clamp(std::max(p0[1], p1[1]), a.y0, a.y1);
      if (x1 > x0 && y1 > y0) paint.rect(list.background, x0, y0, x1, y1, s.colour);
    }
  }

  // Lines, dashed lines, whiskers and markers, clipped to the area.
  auto segment = [&](double x0, double y0, double x1, double y1, double hw, Rgb8 c, bool dashed) {
    if (!clip(a, x0, y0, x1, y1)) return;
    if (!dashed) return paint.stroke(x0, y0, x1, y1, hw, c);
    const double len = std::hypot(x1 - x0, y1 - y0), on = 7 * k, off = 5 * k;
    for (double s = 0; s < len; s += on + off) {
      const double e = std::min(len, s + on);
      paint.stroke(x0 + (x1 - x0) * s / len, y0 + (y1 - y0) * s / len, x0 + (x1 - x0) * e / len,
                   y0 + (y1 - y0) * e / len, hw, c);
    }
  };
  // Lines first, markers over them: the data stays visible where a fit or a guide crosses it.
  using K = PlotSeries::Kind;
  for (const PlotSeries& s : spec.series) {
    if (s.kind == K::Line || s.kind == K::Dashed) {
      for (std::size_t i = 1; i < s.x.size() && i < s.y.size(); ++i) {
        const auto p0 = f.to_pixel(s.x[i - 1], s.y[i - 1]), p1 = f.to_pixel(s.x[i], s.y[i]);
        if (std::isfinite(p0[0] + p0[1] + p1[0] + p1[1]))
          segment(p0[0], p0[1], p1[0], p1[1], 1.0 * k, s.colour, s.kind == K::Dashed);
      }
    }
  }
  for (const PlotSeries& s : spec.series) {
    if (s.kind == K::Markers) {
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        const auto p = f.to_pixel(s.x[i], s.y[i]);
        if (i < s.low.size() && i < s.high.size() && !std::isnan(s.low[i]) && !std::isnan(s.high[i])) {
          const double lo = f.log_y && !(s.low[i] > 0) ? f.y_lo : s.low[i];  // a spread down to 0 runs off a log axis
          const auto q0 = f.to_pixel(s.x[i], lo), q1 = f.to_pixel(s.x[i], s.high[i]);
          if (std::isfinite(q0[0] + q0[1] + q1[1])) {
            segment(q0[0], q0[1], q1[0], q1[1], 0.6 * k, s.colour, false);
            for (double yy : {q0[1], q1[1]}) segment(q0[0] - 3 * k, yy, q0[0] + 3 * k, yy, 0.6 * k, s.colour, false);
          }
        }
        if (std::isfinite(p[0] + p[1]) && p[0] >= a.x0 && p[0] <= a.x1 && p[1] >= a.y0 && p[1] <= a.y1)
          paint.stroke(p[0], p[1], p[0], p[1], s.radius * k, s.colour);
      }
    }
  }

  // The frame, the ticks and their labels.
  const double t = k;
  paint.rect(a.x0 - t, a.y0 - t, a.x1 + t, a.y0, st.outline);
  paint.rect(a.x0 - t, a.y1, a.x1 + t, a.y1 + t, st.outline);
  paint.rect(a.x0 - t, a.y0, a.x0, a.y1, st.outline);
  paint.rect(a.x1, a.y0, a.x1 + t, a.y1, st.outline);
  for (const AxisTick& t : xt) {
    const double px = std::round(a.x0 + t.at);
    paint.rect(px - 0.5 * k, a.y0, px + 0.5 * k, a.y0 + 5 * k, st.outline);
    if (!t.label.empty()) paint.text(t.label, std::round(a.x0 + t.label_from), a.y0 - 3 * k, st.text);
  }
  for (const AxisTick& t : yt) {
    const double py = std::round(a.y0 + t.at);
    paint.rect(a.x0, py - 0.5 * k, a.x0 + 5 * k, py + 0.5 * k, st.outline);
    // The label's box from label_from up: text is placed by its top.
    if (!t.label.empty())
      paint.text(t.label, a.x0 - 5 * k - chars(t.label) * adv, std::round(a.y0 + t.label_from + 13.0 * k), st.text);
  }

  // Title, legend, the axes' labels and the notes.
  double top = height - m;
  if (!spec.title.empty()) paint.text(spec.title, m, top, st.text), top -= line;
  for (const std::vector<int>& row : f.legend_rows) {
    double x = m;
    const double mid = top - std::round(0.45 * line);
    for (int i : row) {
      const PlotSeries& s = spec.series[static_cast<std::size_t>(i)];
      if (s.kind == K::Markers) {
        paint.stroke(x + 11 * k, mid, x + 11 * k, mid, s.radius * k, s.colour);
      } else if (s.kind == K::Bars) {
        paint.rect(x + 5 * k, mid - 5 * k, x + 17 * k, mid + 5 * k, s.colour);
      } else if (s.kind == K::Dashed) {
        paint.stroke(x, mid, x + 8 * k, mid, k, s.colour);
        paint.stroke(x + 14 * k, mid, x + 22 * k, mid, k, s.colour);
      } else {
        paint.stroke(x, mid, x + 22 * k, mid, k, s.colour);
      }
      x = paint.text(s.label, x + 26 * k, top, st.text) + 18 * k;
    }
    top -= line;
  }
  if (!spec.y.label.empty()) paint.text(spec.y.label, m, top, st.text);
  double below = a.y0 - 3 * k - line;
  if (!spec.x.label.empty()) {
    paint.text(spec.x.label, 0.5 * (a.x0 + a.x1) - 0.5 * chars(spec.x.label) * adv, below, st.text);
    below -= line;
  }
  for (const std::string& n : spec.notes) paint.text(n, m, below, st.text), below -= line;

  list.stats.quads = list.background.size() + list.overlay.size();
  list.stats.glyphs = list.glyphs.size();
  return list;
}

}  // namespace granular::render
