#include "render/plot_layout.hpp"

#include <algorithm>
#include <limits>

#include "render/ticks.hpp"

namespace granular::render {
namespace {

using Point = std::array<double, 2>;
using K = PlotSeries::Kind;

bool shown(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// The axis's range from its values, or the spec's where given: padded so that
// no point sits on the frame; a log axis pads in decades.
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

// Liang-Barsky: the part of the segment inside the box; false when none.
bool clip(const PlotBox& r, Point& a, Point& b) {
  double t0 = 0, t1 = 1;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {a[0] - r.x, r.right() - a[0], a[1] - r.y, r.bottom() - a[1]};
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
  const Point a0 = a;
  a = {a0[0] + t0 * dx, a0[1] + t0 * dy};
  b = {a0[0] + t1 * dx, a0[1] + t1 * dy};
  return true;
}

// The pieces of a polyline inside the box: a point off the axis (NaN) or a
// segment leaving the box ends a piece.
std::vector<std::vector<Point>> clipped(const std::vector<Point>& line, const PlotBox& box) {
  std::vector<std::vector<Point>> pieces;
  std::vector<Point> run;
  auto flush = [&] {
    if (run.size() >= 2) pieces.push_back(run);
    run.clear();
  };
  for (std::size_t i = 1; i < line.size(); ++i) {
    Point a = line[i - 1], b = line[i];
    if (!std::isfinite(a[0] + a[1] + b[0] + b[1]) || !clip(box, a, b)) {
      flush();
      continue;
    }
    if (run.empty() || run.back() != a) flush(), run.push_back(a);
    run.push_back(b);
    if (b != line[i]) flush();
  }
  flush();
  return pieces;
}

// A piece cut into dashes `on` long with gaps `off`, the pattern running on
// across its corners.
std::vector<std::vector<Point>> dashes(const std::vector<Point>& piece, double on, double off) {
  std::vector<std::vector<Point>> out;
  std::vector<Point> dash{piece.front()};
  bool drawing = true;
  double left = on;  // of the current dash or gap
  for (std::size_t i = 1; i < piece.size(); ++i) {
    Point a = piece[i - 1];
    const Point b = piece[i];
    double len = std::hypot(b[0] - a[0], b[1] - a[1]);
    while (len > left) {
      const double t = left / len;
      a = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
      len -= left;
      if (drawing) dash.push_back(a), out.push_back(dash), dash.clear();
      else dash = {a};
      drawing = !drawing;
      left = drawing ? on : off;
    }
    left -= len;
    if (drawing) dash.push_back(b);
  }
  if (drawing && dash.size() >= 2) out.push_back(dash);
  return out;
}

class Builder {
 public:
  Builder(const PlotSpec& spec, double width, double height, const PlotLook& look)
      : spec_(spec), look_(look), L_(look.line_height), R_(look.line_height + look.row_gap) {
    out_.width = width, out_.height = height;
  }

  PlotLayout run() {
    ranges();
    place();
    data_area();
    series_lines();
    series_points();
    markers();
    axes();
    head_and_foot();
    return std::move(out_);
  }

 private:
  const PlotSpec& spec_;
  const PlotLook& look_;
  const double L_, R_;  // a line of text; a row of stacked lines
  PlotLayout out_;
  std::vector<AxisTick> x_ticks_, y_ticks_;
  std::vector<std::vector<int>> legend_rows_;  // indices of the series, a row each
  bool legend_beside_y_title_ = false;

  double tick() const { return std::round(0.3 * L_); }
  double gap() const { return std::max(1.0, std::round(0.15 * L_)); }
  double width(const std::string& s) const { return look_.text_width(s); }

  void add(PlotPrimitive p) { out_.primitives.push_back(std::move(p)); }
  void text(std::vector<PlotText>* role, const std::string& s, double x, double y, Rgb8 colour) {
    if (s.empty()) return;
    PlotText t{s, {std::round(x), std::round(y), width(s), L_}, colour};
    if (role) role->push_back(t);
    add(std::move(t));
  }
  void rect(double x, double y, double w, double h, Rgb8 colour) { add(PlotRect{{x, y, w, h}, colour}); }
  // A line in pixels, clipped to the data, cut into dashes where asked.
  void line(const std::vector<Point>& points, double w, Rgb8 colour, double on = 0, double off = 0) {
    for (std::vector<Point>& piece : clipped(points, out_.frame.area)) {
      if (on <= 0) {
        add(PlotPolyline{std::move(piece), w, colour});
        continue;
      }
      for (std::vector<Point>& d : dashes(piece, on, off)) add(PlotPolyline{std::move(d), w, colour});
    }
  }
  bool inside(const Point& p) const {
    const PlotBox& a = out_.frame.area;
    return std::isfinite(p[0] + p[1]) && p[0] >= a.x && p[0] <= a.right() && p[1] >= a.y && p[1] <= a.bottom();
  }
  bool has_points(const PlotSeries& s) const {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (shown(s.x[i], spec_.x.log) && shown(s.y[i], spec_.y.log)) return true;
    return false;
  }

  // The axes' ranges: every point a log axis can show, its whiskers, the bars'
  // widths; with data, the markers, the h-line and the x span too.
  void ranges() {
    std::vector<double> xs, ys;
    bool bars = false;
    out_.empty = true;
    for (const PlotSeries& s : spec_.series) {
      bars = bars || s.kind == K::Bars;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!shown(s.x[i], spec_.x.log) || !shown(s.y[i], spec_.y.log)) continue;
        out_.empty = false;
        xs.push_back(s.x[i]), ys.push_back(s.y[i]);
        if (s.kind == K::Bars) xs.push_back(s.x[i] - 0.5 * s.bar_width), xs.push_back(s.x[i] + 0.5 * s.bar_width);
        if (i < s.low.size()) ys.push_back(s.low[i]);
        if (i < s.high.size()) ys.push_back(s.high[i]);
      }
    }
    if (!out_.empty) {
      for (const PlotMarker& m : spec_.markers) xs.push_back(m.x);
      if (spec_.h_line) ys.push_back(spec_.h_line->y);
      if (spec_.x_span) xs.push_back(spec_.x_span->first), xs.push_back(spec_.x_span->second);
    }
    PlotFrame& f = out_.frame;
    f.log_x = spec_.x.log, f.log_y = spec_.y.log;
    range(spec_.x, xs, false, f.x_lo, f.x_hi);
    range(spec_.y, ys, bars, f.y_lo, f.y_hi);
  }

  AxisRoom y_room() const {
    AxisRoom room;
    room.length = out_.frame.area.h;
    room.extent = [h = L_](const std::string&) { return h; };
    room.gap = gap();
    return room;
  }
  AxisRoom x_room() const {
    AxisRoom room;
    room.length = out_.frame.area.w;
    room.extent = [this](const std::string& s) { return width(s); };
    room.gap = width("  ");
    room.overhang_lo = std::max(0.0, out_.frame.area.x - look_.margin);  // under the y labels
    return room;
  }

  // The legend's rows: all of it on the y title's line when it fits there,
  // else rows as wide as the frame above that line.
  double entry_width(const PlotSeries& s) const { return 2.0 * L_ + width(s.label); }
  double legend_width(const std::vector<int>& row) const {
    double w = 0;
    for (int i : row) w += entry_width(spec_.series[static_cast<std::size_t>(i)]) + (w > 0 ? L_ : 0);
    return w;
  }
  void legend_layout(double room) {
    std::vector<int> all;
    for (int i = 0; i < static_cast<int>(spec_.series.size()); ++i)
      if (!spec_.series[static_cast<std::size_t>(i)].label.empty() && has_points(spec_.series[static_cast<std::size_t>(i)]))
        all.push_back(i);
    if (all.empty()) return;
    const double beside = room - (spec_.y.label.empty() ? 0 : width(spec_.y.label) + L_);
    if (legend_width(all) <= beside) {
      legend_beside_y_title_ = true;
      legend_rows_ = {all};
      return;
    }
    for (int i : all) {
      std::vector<int> grown = legend_rows_.empty() ? std::vector<int>{} : legend_rows_.back();
      grown.push_back(i);
      if (legend_rows_.empty() || legend_width(grown) > room) legend_rows_.push_back({i});
      else legend_rows_.back() = grown;
    }
  }

  // The data area: what the head and the foot leave; its left edge after the
  // y labels, which depend on its height.
  void place() {
    const double m = look_.margin, W = out_.width, H = out_.height;
    legend_layout(W - 2 * m);
    double top = m;
    if (!spec_.title.empty()) top += R_;
    if (!legend_beside_y_title_) top += static_cast<double>(legend_rows_.size()) * R_;
    if (!spec_.y.label.empty() || legend_beside_y_title_) top += R_;
    top += static_cast<double>(spec_.markers.size() + (h_label_above() ? 1 : 0)) * R_;
    top += gap();
    double below = tick() + gap() + L_;
    if (!spec_.x.label.empty()) below += R_;
    below += static_cast<double>(spec_.notes.size()) * R_;
    PlotBox& a = out_.frame.area;
    a.y = std::round(top);
    a.h = std::max(1.0, std::round(H - m - below) - a.y);
    y_ticks_ = axis_ticks(out_.frame.y_lo, out_.frame.y_hi, out_.frame.log_y, y_room(), spec_.y.whole);
    double widest = 0;
    for (const AxisTick& t : y_ticks_) widest = std::max(widest, width(t.label));
    a.x = std::round(m + widest + tick() + gap());
    a.w = std::max(1.0, std::round(W - m - tick()) - a.x);
    x_ticks_ = axis_ticks(out_.frame.x_lo, out_.frame.x_hi, out_.frame.log_x, x_room(), spec_.x.whole);
  }

  // The area, its grid at the ticks, the bars, the h-line: under the data's lines and points.
  void data_area() {
    const PlotFrame& f = out_.frame;
    const PlotBox& a = f.area;
    const double pen = look_.pen;
    rect(a.x, a.y, a.w, a.h, look_.area);
    for (const AxisTick& t : x_ticks_) rect(std::round(a.x + t.at) - 0.5 * pen, a.y, pen, a.h, look_.grid);
    for (const AxisTick& t : y_ticks_) rect(a.x, std::round(a.bottom() - t.at) - 0.5 * pen, a.w, pen, look_.grid);
    for (const PlotSeries& s : spec_.series) {
      if (s.kind != K::Bars) continue;
      for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
        if (!shown(s.x[i], f.log_x) || !shown(s.y[i], f.log_y)) continue;
        const Point p0 = f.to_pixel(s.x[i] - 0.5 * s.bar_width, f.log_y ? f.y_lo : 0.0);
        const Point p1 = f.to_pixel(s.x[i] + 0.5 * s.bar_width, s.y[i]);
        const double x0 = std::clamp(std::min(p0[0], p1[0]) + 0.5 * pen, a.x, a.right());
        const double x1 = std::clamp(std::max(p0[0], p1[0]) - 0.5 * pen, a.x, a.right());
        const double y0 = std::clamp(std::min(p0[1], p1[1]), a.y, a.bottom());
        const double y1 = std::clamp(std::max(p0[1], p1[1]), a.y, a.bottom());
        if (x1 > x0 && y1 > y0) rect(x0, y0, x1 - x0, y1 - y0, s.colour);
      }
    }
    if (!spec_.h_line || out_.empty) return;
    const PlotHLine& h = *spec_.h_line;
    const double y = f.to_pixel(f.x_lo, h.y)[1];
    if (!(y >= a.y && y <= a.bottom())) return;
    line({{a.x, y}, {a.right(), y}}, pen, h.colour);
    if (h.label.empty()) return;
    if (!h.label_right) {
      // Above the data on a line of its own, in the line's colour, as a marker's
      // label is: on the data it sat on the curve it is drawn against (the GUI's
      // E_k plot, whose kinetic energy zigzags across the relaxation threshold).
      const double ly = a.y - gap() - static_cast<double>(spec_.markers.size() + 1) * R_;
      const std::string t = "- " + h.label;
      text(&out_.marker_labels, t, std::clamp(a.x, look_.margin, std::max(look_.margin, out_.width - look_.margin - width(t))),
           ly, h.colour);
      return;
    }
    // At the right end of the line; one wider than a quarter of the plot would
    // cover its data: the line alone then.
    const double w = width(h.label);
    if (4 * w >= a.w) return;
    text(nullptr, h.label, a.right() - 0.3 * L_ - w, y - L_ >= a.y ? y - L_ : y + 1, h.colour);
  }

  bool h_label_above() const { return spec_.h_line && !spec_.h_line->label.empty() && !spec_.h_line->label_right; }

  std::vector<Point> pixels(const std::vector<double>& x, const std::vector<double>& y) const {
    std::vector<Point> p;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i) p.push_back(out_.frame.to_pixel(x[i], y[i]));
    return p;
  }

  // Lines first, points over them: the data stays visible where a fit or a guide crosses it.
  void series_lines() {
    const double s = look_.point_scale;
    for (const PlotSeries& q : spec_.series) {
      if (q.kind == K::Line || q.kind == K::MarkedLine) line(pixels(q.x, q.y), look_.data_pen, q.colour);
      if (q.kind == K::Dashed) line(pixels(q.x, q.y), look_.data_pen, q.colour, 7 * s, 5 * s);
    }
  }

  void point(const PlotSeries& q, double x, double y) {
    const double r = q.radius * look_.point_scale;
    if (q.hollow) add(PlotRing{x, y, r, 0.38 * r, q.colour});
    else add(PlotDot{x, y, r, q.colour});
  }

  void series_points() {
    const PlotFrame& f = out_.frame;
    const double s = look_.point_scale, w = 1.2 * look_.pen;
    for (const PlotSeries& q : spec_.series) {
      if (q.kind != K::Markers && q.kind != K::MarkedLine) continue;
      for (std::size_t i = 0; i < q.x.size() && i < q.y.size(); ++i) {
        if (i < q.low.size() && i < q.high.size() && !std::isnan(q.low[i]) && !std::isnan(q.high[i])) {
          const double lo = f.log_y && !(q.low[i] > 0) ? f.y_lo : q.low[i];  // a spread down to 0 runs off a log axis
          const Point a = f.to_pixel(q.x[i], lo), b = f.to_pixel(q.x[i], q.high[i]);
          if (std::isfinite(a[0] + a[1] + b[1])) {
            line({a, b}, w, q.colour);
            for (double y : {a[1], b[1]}) line({{a[0] - 3 * s, y}, {a[0] + 3 * s, y}}, w, q.colour);
          }
        }
        const Point p = f.to_pixel(q.x[i], q.y[i]);
        if (inside(p)) point(q, p[0], p[1]);
      }
    }
  }

  // Each marker a dashed line over the data, its label on its own line above
  // the data, beside the line, never wrapped.
  void markers() {
    const PlotBox& a = out_.frame.area;
    const double s = look_.point_scale;
    double label_y = a.y - gap() - static_cast<double>(spec_.markers.size()) * R_;
    for (const PlotMarker& m : spec_.markers) {
      const double x = out_.frame.to_pixel(m.x, out_.frame.y_lo)[0], y = label_y;
      label_y += R_;
      if (!(x >= a.x && x <= a.right())) continue;
      line({{x, a.y}, {x, a.bottom()}}, look_.data_pen, m.colour, 3 * s, 3 * s);
      // Wider than the frame (a plot docked in a narrow column): without the
      // parenthesis that names the estimate, rather than cut at the frame's edge.
      std::string label = m.label;
      const std::size_t paren = label.find(" (");
      if (width(label) > out_.width - 2 * look_.margin && paren != std::string::npos) label.resize(paren);
      const double w = width(label);
      double lx = x + 0.25 * L_ + w < a.right() ? x + 0.25 * L_ : std::max(a.x - 0.5 * L_, x - 0.25 * L_ - w);
      lx = std::clamp(lx, look_.margin, std::max(look_.margin, out_.width - look_.margin - w));
      text(&out_.marker_labels, label, lx, y, m.colour);
    }
  }

  // The frame, the ticks (outward) and their labels.
  void axes() {
    const PlotBox& a = out_.frame.area;
    const double p = look_.pen, t = tick();
    rect(a.x - p, a.y - p, a.w + 2 * p, p, look_.axis);
    rect(a.x - p, a.bottom(), a.w + 2 * p, p, look_.axis);
    rect(a.x - p, a.y, p, a.h, look_.axis);
    rect(a.right(), a.y, p, a.h, look_.axis);
    for (const AxisTick& k : x_ticks_) {
      rect(std::round(a.x + k.at) - 0.5 * p, a.bottom(), p, t, look_.axis);
      text(&out_.x_labels, k.label, a.x + k.label_from, a.bottom() + t + gap(), look_.text);
    }
    for (const AxisTick& k : y_ticks_) {
      rect(a.x - t, std::round(a.bottom() - k.at) - 0.5 * p, t, p, look_.axis);
      text(&out_.y_labels, k.label, a.x - t - gap() - width(k.label), a.bottom() - k.label_from - L_, look_.text);
    }
  }

  // A legend entry's swatch: the series as drawn, in a box two lines wide less a gap.
  void swatch(const PlotSeries& q, double x, double mid) {
    const double w = 1.7 * L_, s = look_.point_scale;
    PlotSeries small = q;
    small.radius = std::min(q.radius, 0.4 * L_ / s);
    if (q.kind == K::Bars) return rect(x + 0.25 * w, mid - 0.375 * L_, 0.5 * w, 0.75 * L_, q.colour);
    if (q.kind == K::Dashed) {
      add(PlotPolyline{{{x, mid}, {x + 0.38 * w, mid}}, look_.data_pen, q.colour});
      add(PlotPolyline{{{x + 0.62 * w, mid}, {x + w, mid}}, look_.data_pen, q.colour});
      return;
    }
    if (q.kind == K::Line || q.kind == K::MarkedLine) add(PlotPolyline{{{x, mid}, {x + w, mid}}, look_.data_pen, q.colour});
    if (q.kind == K::Markers || q.kind == K::MarkedLine) point(small, x + 0.5 * w, mid);
  }
  void legend_row(const std::vector<int>& row, double y) {
    double x = std::max(look_.margin, out_.width - look_.margin - legend_width(row));  // a row too wide runs off at the right
    for (int i : row) {
      const PlotSeries& q = spec_.series[static_cast<std::size_t>(i)];
      swatch(q, x, y + 0.5 * L_);
      text(&out_.legend, q.label, x + 2.0 * L_, y, look_.text);
      x += entry_width(q) + L_;
    }
  }

  // Title, legend and y title above the data; x title and notes below it.
  void head_and_foot() {
    const PlotBox& a = out_.frame.area;
    const double m = look_.margin;
    double y = look_.margin;
    if (!spec_.title.empty()) text(&out_.titles, spec_.title, m, y, look_.text), y += R_;
    if (!legend_beside_y_title_)
      for (const std::vector<int>& row : legend_rows_) legend_row(row, y), y += R_;
    if (!spec_.y.label.empty() || legend_beside_y_title_) {
      text(&out_.titles, spec_.y.label, m, y, look_.text);
      if (legend_beside_y_title_) legend_row(legend_rows_.front(), y);
    }
    double below = a.bottom() + tick() + gap() + L_ + look_.row_gap;
    if (!spec_.x.label.empty()) {
      text(&out_.titles, spec_.x.label, a.x + 0.5 * (a.w - width(spec_.x.label)), below, look_.text);
      below += R_;
    }
    for (const std::string& n : spec_.notes) text(&out_.titles, n, m, below, look_.text), below += R_;
    if (out_.empty) text(nullptr, spec_.empty_note, a.x + 0.5 * L_, a.y + 0.5 * L_, look_.text);
  }
};

}  // namespace

std::array<double, 2> PlotFrame::to_pixel(double x, double y) const {
  auto t = [](double v, double lo, double hi, bool log) {
    if (log) return v > 0 ? std::log10(v / lo) / std::log10(hi / lo) : NAN;
    return (v - lo) / (hi - lo);
  };
  return {area.x + t(x, x_lo, x_hi, log_x) * area.w, area.bottom() - t(y, y_lo, y_hi, log_y) * area.h};
}

PlotLayout lay_out_plot(const PlotSpec& spec, double width, double height, const PlotLook& look) {
  return Builder(spec, width, height, look).run();
}

void paint(const PlotLayout& layout, PlotPainter& painter) {
  struct Visit {
    PlotPainter& p;
    void operator()(const PlotRect& r) const { p.rect(r); }
    void operator()(const PlotPolyline& l) const { p.polyline(l); }
    void operator()(const PlotDot& d) const { p.dot(d); }
    void operator()(const PlotRing& r) const { p.ring(r); }
    void operator()(const PlotText& t) const { p.text(t); }
  };
  for (const PlotPrimitive& q : layout.primitives) std::visit(Visit{painter}, q);
}

}  // namespace granular::render
