// Plots (plot.hpp, plot_layout.hpp, plot_draw_list.hpp) and the ensemble's plots
// (ensemble_plots.hpp): the ticks, where a value lands, what the renderer draws
// there, and that the ensemble's markers, whiskers and fit lines are its
// members' own numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <tuple>

#include <fmt/format.h>

#include "render/ensemble_plots.hpp"
#include "render/plot_draw_list.hpp"
#include "render/ticks.hpp"
#include "render_test_util.hpp"

namespace {

using namespace granular;
using namespace granular::render;
using granular::render::testing::at;
using granular::render::testing::close;
using granular::render::testing::rgb;

// A pixel of the picture at a layout's point (pixels from the top).
std::array<int, 3> at_layout(const Image& img, const std::array<double, 2>& p) {
  return at(img, p[0], img.height - p[1]);
}

PlotLayout png_layout(const PlotSpec& s, int w, int h) {
  const FontAtlas font(font_scale_for(w, h));
  return png_plot_layout(s, w, h, Style{}, font);
}

TEST(Ticks, LogTickLabels) {
  AxisRoom room;
  room.length = 500;
  room.extent = [](const std::string& t) { return 7.0 * t.size(); };
  EXPECT_TRUE(axis_ticks(-1, 10, true, room).empty());
  EXPECT_EQ(log_tick_label(1e-4), "1e-4");
  EXPECT_EQ(log_tick_label(5e-3), "5e-3");
  EXPECT_EQ(log_tick_label(0.2), "0.2");
  EXPECT_EQ(log_tick_label(1), "1");
  EXPECT_EQ(log_tick_label(1000), "1000");
  EXPECT_EQ(log_tick_label(1e5), "1e5");
}

TEST(Ticks, LinearTicksAreWholeMultiplesOfANiceStep) {
  const std::vector<double> t = linear_ticks(0.8021, 0.8437);
  ASSERT_GE(t.size(), 4u);
  const double step = tick_step(0.8437 - 0.8021);
  EXPECT_DOUBLE_EQ(step, 0.01);
  for (double v : t) {
    EXPECT_GE(v, 0.8021);
    EXPECT_LE(v, 0.8437);
    EXPECT_NEAR(std::remainder(v, step), 0.0, 1e-12);
  }
  EXPECT_EQ(tick_label(0.81, step), "0.81");
  EXPECT_EQ(tick_label(0.0, step), "0");
}

// The one tick rule (axis_ticks) on axes of every length the GUI and the PNGs
// have: the labels' boxes, measured as the monospaced font draws them (7 px a
// character across, 13 px a line), never overlap and stay in the room; every
// decade in a log range is ticked; 2 and 5 between come when they fit; an axis
// with room for two labels has two (#30 item 9: the Z_rf - 4 plot had no y
// labels and one x label, the E_k time axis ran "1.4e+04" into "1.6e+04").
TEST(Ticks, LabelsNeverOverlapAndEveryDecadeIsTicked) {
  const std::vector<std::pair<double, double>> logs = {{1e-4, 3e-2}, {0.05, 0.8}, {1e-6, 1e2}, {0.3, 0.45},
                                                       {2e-3, 5e-3}, {1.2e-3, 0.6}, {3e-5, 0.2}, {0.9, 1.1e4}};
  const std::vector<std::pair<double, double>> linears = {{0.76, 0.9}, {0, 1.18e-5}, {12000, 17500}, {-0.002, 0.003},
                                                          {0.8021, 0.8437}, {0, 1e6}};
  for (bool across : {true, false}) {
    AxisRoom room;
    room.extent = across ? std::function<double(const std::string&)>([](const std::string& t) { return 7.0 * t.size(); })
                         : std::function<double(const std::string&)>([](const std::string&) { return 13.0; });
    room.gap = 4;
    room.overhang_lo = across ? 20 : 0;
    for (double length : {40.0, 60.0, 84.0, 150.0, 260.0, 500.0, 1000.0}) {
      room.length = length;
      auto check = [&](double lo, double hi, bool log) {
        SCOPED_TRACE(::testing::Message() << (log ? "log " : "linear ") << lo << " .. " << hi << ", " << length
                                          << " px " << (across ? "across" : "up"));
        const std::vector<AxisTick> t = axis_ticks(lo, hi, log, room);
        double end = -1e300, widest = 0;
        int labels = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
          EXPECT_GE(t[i].at, -1e-9);
          EXPECT_LE(t[i].at, length + 1e-9);
          if (i > 0) {
            EXPECT_GT(t[i].value, t[i - 1].value);
          }
          if (t[i].label.empty()) continue;
          const double e = room.extent(t[i].label);
          widest = std::max(widest, e);
          EXPECT_GE(t[i].label_from, end + room.gap - 1e-9) << "label " << t[i].label << " overlaps the one before";
          EXPECT_GE(t[i].label_from, -room.overhang_lo - 1e-9) << t[i].label;
          EXPECT_LE(t[i].label_from + e, length + room.overhang_hi + 1e-9) << t[i].label;
          EXPECT_LE(std::abs(t[i].label_from + 0.5 * e - t[i].at), 0.5 * e + 1e-9) << "label off its tick";
          end = t[i].label_from + e;
          ++labels;
        }
        if (log)
          for (int k = static_cast<int>(std::floor(std::log10(lo))); k <= static_cast<int>(std::ceil(std::log10(hi))); ++k) {
            const double d = std::pow(10.0, k);
            if (d >= lo && d <= hi) {
              EXPECT_TRUE(std::any_of(t.begin(), t.end(), [&](const AxisTick& a) { return std::abs(a.value / d - 1) < 1e-9; }))
                  << "no tick at " << d;
            }
          }
        if (length >= 4 * (across ? 7.0 * 6 : 13.0) + 3 * room.gap) {
          EXPECT_GE(labels, 2) << "room for two labels";
        }
        return t;
      };
      for (const auto& [lo, hi] : logs) check(lo, hi, true);
      for (const auto& [lo, hi] : linears) check(lo, hi, false);
      if (across && length == 1000.0) {
        const std::vector<AxisTick> t = check(1e-4, 3e-2, true);  // room: 2 and 5 between the decades
        for (double v : {2e-4, 5e-4, 2e-3, 5e-3})
          EXPECT_TRUE(std::any_of(t.begin(), t.end(), [&](const AxisTick& a) {
            return std::abs(a.value / v - 1) < 1e-9 && !a.label.empty();
          })) << v;
        const std::vector<AxisTick> time = check(12000, 17500, false);
        for (const AxisTick& a : time) {
          if (!a.label.empty()) {
            EXPECT_EQ(a.label.find('e'), std::string::npos) << a.label;  // 14000, not 1.4e+04
          }
        }
      }
    }
  }
}

PlotSpec log_log_spec() {
  PlotSpec s;
  s.title = "test";
  s.x = {"x", true, 1e-4, 1e-1};
  s.y = {"y", true, 1e-3, 1.0};
  return s;
}

TEST(Plot, FrameMapsTheRangeOntoTheAreaLogarithmically) {
  const PlotFrame f = png_layout(log_log_spec(), 800, 600).frame;
  const auto lo = f.to_pixel(1e-4, 1e-3), hi = f.to_pixel(1e-1, 1.0), mid = f.to_pixel(std::sqrt(1e-5), std::sqrt(1e-3));
  EXPECT_NEAR(lo[0], f.area.x, 1e-9);
  EXPECT_NEAR(lo[1], f.area.bottom(), 1e-9);  // y down: the low end at the bottom
  EXPECT_NEAR(hi[0], f.area.right(), 1e-9);
  EXPECT_NEAR(hi[1], f.area.y, 1e-9);
  EXPECT_NEAR(mid[0], f.area.x + 0.5 * f.area.w, 1e-9);
  EXPECT_NEAR(mid[1], f.area.y + 0.5 * f.area.h, 1e-9);
  EXPECT_TRUE(std::isnan(f.to_pixel(-1.0, 0.1)[0]));  // no logarithm
  EXPECT_GT(f.area.w, 600);  // the labels take a margin, not the picture
  EXPECT_GT(f.area.h, 400);
}

TEST(Plot, RangesFromTheDataHoldEveryPointAndBarsStartAtZero) {
  PlotSpec s;
  PlotSeries m;
  m.x = {1, 2, 3};
  m.y = {5, -2, 7};
  m.low = {4, -3, 6};
  m.high = {6, -1, 9};
  s.series.push_back(m);
  PlotFrame f = png_layout(s, 640, 480).frame;
  EXPECT_LT(f.x_lo, 1);
  EXPECT_GT(f.x_hi, 3);
  EXPECT_LT(f.y_lo, -3);
  EXPECT_GT(f.y_hi, 9);
  s.y.log = true;  // only the values > 0 count
  f = png_layout(s, 640, 480).frame;
  EXPECT_GT(f.y_lo, 0);
  EXPECT_LT(f.y_lo, 4);
  EXPECT_GT(f.y_hi, 9);
  PlotSpec b;
  PlotSeries bars;
  bars.kind = PlotSeries::Kind::Bars;
  bars.x = {0.81, 0.82};
  bars.y = {2, 3};
  bars.bar_width = 0.01;
  b.series.push_back(bars);
  f = png_layout(b, 640, 480).frame;
  EXPECT_EQ(f.y_lo, 0.0);
  EXPECT_LE(f.x_lo, 0.805);
  EXPECT_GE(f.x_hi, 0.825);
}

// What the renderer draws where the frame says: a marker, a line between two
// points, a bar, and the plot area's own colour elsewhere.
TEST(RenderPixels, PlotMarkersLinesAndBarsLandWhereTheFrameSays) {
  const int W = 800, H = 600;
  Headless h(W, H);
  PlotSpec s = log_log_spec();
  const Rgb8 red{230, 40, 40}, green{40, 220, 60}, blue{50, 80, 240};
  PlotSeries marker, line;
  marker.colour = red;
  marker.x = {1e-3};
  marker.y = {0.1};
  marker.label = "a marker";
  line.kind = PlotSeries::Kind::Line;
  line.colour = green;
  line.x = {1e-4, 1e-1};
  line.y = {1e-3, 1e-3 * std::pow(1e3, 0.5)};  // slope 1/2 on these axes: through (10^-2.5, 10^-2.25)
  line.label = "a line";
  s.series = {line, marker};
  const FontAtlas& font = h.renderer().font(font_scale_for(W, H));
  const PlotFrame f = png_plot_layout(s, W, H, h.renderer().style(), font).frame;
  const Image img = h.render(build_plot(s, h.renderer().style(), W, H, font));

  const auto pm = f.to_pixel(1e-3, 0.1);
  EXPECT_TRUE(close(at_layout(img, pm), rgb(red), 8)) << "the marker's centre";
  const auto pl = f.to_pixel(std::pow(10.0, -2.5), std::pow(10.0, -2.25));
  EXPECT_TRUE(close(at_layout(img, pl), rgb(green), 40)) << "a point of the line between its ends";
  const auto off = f.to_pixel(3e-2, 0.3);  // nothing drawn there (no tick: no grid line)
  const Style st;
  EXPECT_TRUE(close(at_layout(img, off), rgb(st.cell), 2)) << "the plot area elsewhere";
  EXPECT_TRUE(close(at(img, 2, 2), rgb(st.background), 2)) << "outside the area";

  PlotSpec b;
  PlotSeries bars;
  bars.kind = PlotSeries::Kind::Bars;
  bars.colour = blue;
  bars.x = {1.0, 2.0};
  bars.y = {3.0, 1.0};
  bars.bar_width = 0.8;
  b.series = {bars};
  b.y.whole = true;
  const PlotFrame fb = png_plot_layout(b, W, H, h.renderer().style(), font).frame;
  const Image bi = h.render(build_plot(b, h.renderer().style(), W, H, font));
  const auto inside = fb.to_pixel(1.0, 2.5), above = fb.to_pixel(2.0, 2.0);
  EXPECT_TRUE(close(at_layout(bi, inside), rgb(blue), 2)) << "inside the tall bar";
  EXPECT_FALSE(close(at_layout(bi, above), rgb(blue), 30)) << "above the short bar";
}

// A spec with all of it: a title, log axes over several decades, a legend too
// long for one line, markers, an h-line, notes.
PlotSpec everything_spec() {
  PlotSpec s;
  s.title = "everything";
  s.x = {"nu - nu_J", true};
  s.y = {"Z_rf - 4 (contacts per grain)", true};
  const Rgb8 colours[4] = {{120, 190, 255}, {255, 170, 60}, {255, 110, 200}, {140, 220, 140}};
  for (int k = 0; k < 4; ++k) {
    PlotSeries q;
    q.kind = k == 2 ? PlotSeries::Kind::Markers : k == 3 ? PlotSeries::Kind::Dashed : PlotSeries::Kind::MarkedLine;
    q.hollow = k == 2;
    q.colour = colours[k];
    q.label = fmt::format("series {} with a long label", k);
    for (int i = 0; i <= 20; ++i) {
      const double x = 1e-5 * std::pow(10.0, 0.2 * i);
      q.x.push_back(x), q.y.push_back((k + 1) * 0.3 * std::pow(x, 0.5));
    }
    s.series.push_back(q);
  }
  s.markers = {{3e-4, "nu_c 0.8412 (onset + P fit)"}, {2e-2, "nu_J 0.8437 (bisection)", {120, 220, 255}}};
  s.h_line = PlotHLine{1e-2, "threshold"};
  s.notes = {"a note under the x axis"};
  return s;
}

bool overlap(const PlotBox& a, const PlotBox& b) {
  return a.x < b.right() && b.x < a.right() && a.y < b.bottom() && b.y < a.bottom();
}

// The layout's contract, for the GUI's font metrics (13 px lines, no row gap,
// 7 px a character) and the PNG's at scale 2 (26 px lines, 14 px a character):
// every text inside the frame, no two labels overlapping, the markers' labels
// above the data, every decade on the log axes ticked, lines inside the data.
TEST(PlotLayout, LabelsStayInTheFrameApartAndOffTheData) {
  const PlotSpec spec = everything_spec();
  PlotLook gui;
  gui.text_width = [](std::string_view s) { return 7.0 * static_cast<double>(decode_utf8(s).size()); };
  PlotLook png = gui;
  png.line_height = 26, png.row_gap = 8, png.margin = 19, png.pen = 2, png.data_pen = 4, png.point_scale = 2;
  png.text_width = [](std::string_view s) { return 14.0 * static_cast<double>(decode_utf8(s).size()); };
  for (const auto& [look, w, h] : {std::tuple{gui, 560.0, 300.0}, std::tuple{png, 1920.0, 1080.0}}) {
    SCOPED_TRACE(::testing::Message() << w << " x " << h);
    const PlotLayout L = lay_out_plot(spec, w, h, look);
    const PlotBox& a = L.frame.area;
    EXPECT_GT(a.w, 0.5 * w);
    EXPECT_GT(a.h, 0.3 * h);
    std::vector<const PlotText*> labels;
    for (const auto* role : {&L.x_labels, &L.y_labels, &L.marker_labels, &L.legend, &L.titles})
      for (const PlotText& t : *role) labels.push_back(&t);
    EXPECT_GE(L.x_labels.size(), 2u);
    EXPECT_GE(L.y_labels.size(), 2u);
    EXPECT_EQ(L.marker_labels.size(), 3u);  // the two markers' and the h-line's, all above the data
    EXPECT_EQ(L.legend.size(), 4u);
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const PlotBox& b = labels[i]->box;
      EXPECT_TRUE(b.x >= 0 && b.y >= 0 && b.right() <= w && b.bottom() <= h) << labels[i]->text << " leaves the frame";
      EXPECT_FALSE(overlap(b, a)) << labels[i]->text << " lies on the data";
      for (std::size_t j = i + 1; j < labels.size(); ++j)
        EXPECT_FALSE(overlap(b, labels[j]->box)) << labels[i]->text << " overlaps " << labels[j]->text;
    }
    for (const PlotText& t : L.marker_labels) EXPECT_LE(t.box.bottom(), a.y) << t.text << " is not above the data";
    for (const PlotText& t : L.x_labels) EXPECT_GE(t.box.y, a.bottom()) << t.text;
    for (const PlotText& t : L.y_labels) EXPECT_LE(t.box.right(), a.x) << t.text;
    for (const auto& [lo, hi, role] : {std::tuple{L.frame.x_lo, L.frame.x_hi, &L.x_labels},
                                       std::tuple{L.frame.y_lo, L.frame.y_hi, &L.y_labels}})
      for (int k = static_cast<int>(std::ceil(std::log10(lo))); std::pow(10.0, k) <= hi; ++k) {
        // a tick at every decade: its grid line (and a label, these axes have room)
        const std::string label = log_tick_label(std::pow(10.0, k));
        EXPECT_TRUE(std::any_of(role->begin(), role->end(), [&](const PlotText& t) { return t.text == label; }))
            << "no label at 1e" << k;
      }
    for (const PlotPrimitive& p : L.primitives)
      if (const auto* l = std::get_if<PlotPolyline>(&p))
        for (const auto& q : l->points) {
          const bool in_data = q[0] >= a.x - 1e-9 && q[0] <= a.right() + 1e-9 && q[1] >= a.y - 1e-9 && q[1] <= a.bottom() + 1e-9;
          const bool in_legend = q[1] < a.y;  // the legend's swatches
          EXPECT_TRUE(in_data || in_legend) << q[0] << ", " << q[1];
        }
  }
}

// A plot docked in a narrow column (the GUI at 800 x 600): a marker's label too
// wide for the frame drops the parenthesis naming its estimate and stays inside,
// where it was cut at the frame's edge; one that fits keeps it.
TEST(PlotLayout, AMarkerLabelTooWideForTheFrameIsShortened) {
  PlotSpec s;
  PlotSeries q;
  q.x = {0.80, 0.82, 0.84, 0.86};
  q.y = {0.0, 0.5, 3.9, 4.3};
  s.series.push_back(q);
  s.markers = {{0.8362, "nu_c 0.8362 (onset + P fit, the sweep's estimate)"}};
  PlotLook look;
  look.text_width = [](std::string_view t) { return 7.0 * static_cast<double>(decode_utf8(t).size()); };
  for (double w : {220.0, 900.0}) {
    const PlotLayout L = lay_out_plot(s, w, 200, look);
    ASSERT_EQ(L.marker_labels.size(), 1u);
    const PlotText& t = L.marker_labels[0];
    EXPECT_GE(t.box.x, 0.0);
    EXPECT_LE(t.box.right(), w) << t.text;
    EXPECT_EQ(t.text, w < 500 ? "nu_c 0.8362" : s.markers[0].label);
  }
}

// Each primitive as a painter receives it, in words.
struct RecordingPainter final : PlotPainter {
  std::vector<std::string> calls;
  void rect(const PlotRect& r) override { calls.push_back(fmt::format("rect {} {} {} {}", r.box.x, r.box.y, r.box.w, r.box.h)); }
  void polyline(const PlotPolyline& l) override { calls.push_back(fmt::format("line {} {}", l.points.size(), l.width)); }
  void dot(const PlotDot& d) override { calls.push_back(fmt::format("dot {} {} {}", d.x, d.y, d.radius)); }
  void ring(const PlotRing& r) override { calls.push_back(fmt::format("ring {} {} {}", r.x, r.y, r.radius)); }
  void text(const PlotText& t) override { calls.push_back("text " + t.text); }
};

// The one path: a painter sees the layout's primitives, all and in order, and
// the PNG's draw list is made of exactly them (a quad a rectangle, a stroke a
// segment or a dot, 16 a ring, a glyph a visible character); the GUI's painter
// is handed the same by the same paint() (gui/plots.cpp).
TEST(PlotLayout, PaintersReceiveTheLayoutsPrimitives) {
  const PlotSpec spec = everything_spec();
  const FontAtlas font(1);
  const PlotLayout L = png_plot_layout(spec, 960, 640, Style{}, font);
  RecordingPainter a, b;
  paint(L, a);
  paint(L, b);
  EXPECT_EQ(a.calls, b.calls);
  ASSERT_EQ(a.calls.size(), L.primitives.size());
  std::size_t rects = 0, strokes = 0, glyphs = 0, dots = 0, rings = 0;
  for (const PlotPrimitive& p : L.primitives) {
    if (std::holds_alternative<PlotRect>(p)) ++rects;
    if (const auto* l = std::get_if<PlotPolyline>(&p)) strokes += l->points.size() - 1;
    if (std::holds_alternative<PlotDot>(p)) ++strokes, ++dots;
    if (std::holds_alternative<PlotRing>(p)) strokes += 16, ++rings;
    if (const auto* t = std::get_if<PlotText>(&p))
      for (char32_t c : decode_utf8(t->text)) glyphs += c != U' ';
  }
  EXPECT_GT(dots, 0u);
  EXPECT_GT(rings, 0u);
  const DrawList list = plot_draw_list(L, font);
  EXPECT_EQ(list.background.size() + list.overlay.size(), rects);
  EXPECT_EQ(list.strokes.size(), strokes);
  EXPECT_EQ(list.glyphs.size(), glyphs);
}

// D(omega)'s counts on the shared grid: linear below w_star (half the plateau
// at w_star / 2), a plateau to 1, a peak of three times it to 3.
ModeCounts plateau_counts(double w_star) {
  ModeCounts c;
  c.first_bin = static_cast<int>(std::floor(kDosBinsPerDecade * std::log10(w_star))) - 6;
  for (int k = c.first_bin; k < 4; ++k) {
    const double lo = std::pow(10.0, k / 8.0), hi = std::pow(10.0, (k + 1) / 8.0), w = std::sqrt(lo * hi);
    c.count.push_back(std::llround(200000.0 * (w < w_star ? w / w_star : w < 1.0 ? 1.0 : 3.0) * (hi - lo)));
  }
  return c;
}

// A member with the ensemble's dnu series and Z_rf - Z_c = a dnu^b, P - P_J = c dnu;
// G = a dnu^(1/2) (G_simple and G_pure a +- 10 % apart), B = 0.4 + c, and
// D(omega) whose omega* is 0.15 dnu^(1/2).
MemberResult synthetic_member(std::uint64_t seed, int n, double nu_j, double a, double b, double c) {
  MemberResult r;
  r.member = {seed, n};
  r.grains = n;
  r.nu_j = nu_j;
  r.z_c = 3.9, r.pressure_at_j = 1e-5;
  for (double d : {1e-4, 1e-3, 1e-2}) {
    AbovePoint p;
    p.dnu = d, p.nu = nu_j + d;
    p.z_rattler_free = r.z_c + a * std::pow(d, b);
    p.pressure = r.pressure_at_j + c * d;
    p.isostatic_excess = 100.0 * a * std::pow(d, 0.45);  // contacts above isostatic: another exponent than Z's
    p.backbone = n;
    p.shear_simple = 1.1 * a * std::sqrt(d), p.shear_pure = 0.9 * a * std::sqrt(d);
    p.bulk = 0.4 + c;
    p.modes = plateau_counts(0.3 * std::sqrt(d));
    p.omega_star = omega_star(pooled_density_of_states({&p.modes}));
    r.above.push_back(p);
  }
  return r;
}

TEST(EnsemblePlots, MarkersAreTheSeedMeansAndWhiskersTheirSpread) {
  std::vector<MemberResult> m = {synthetic_member(1, 100, 0.83, 2.0, 0.5, 0.3),
                                 synthetic_member(2, 100, 0.84, 4.0, 0.5, 0.5),
                                 synthetic_member(3, 100, 0.82, 3.0, 0.5, 0.4)};
  const std::vector<EnsembleSummary> sizes = {summarise(m, 50)};
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, sizes);
  ASSERT_EQ(plots.size(), 7u);  // one size: no plots against N
  EXPECT_EQ(plots[0].file, "z_excess.png");
  const PlotSeries& z = plots[0].spec.series[0];
  ASSERT_EQ(z.x.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double d = z.x[i], s = std::sqrt(d);
    EXPECT_NEAR(z.y[i], 3.0 * s, 1e-9 * s);                   // mean of 2, 4, 3 times sqrt(dnu)
    EXPECT_NEAR(z.low[i], (2.0 + 0.32 * 1.0) * s, 1e-9 * s);  // 16th percentile of {2, 3, 4}
    EXPECT_NEAR(z.high[i], (3.0 + 0.68 * 1.0) * s, 1e-9 * s);
  }
  // The fit line is the summary's pooled fit: exponent 1/2 here.
  const PlotSeries& fit = plots[0].spec.series[1];
  EXPECT_EQ(fit.kind, PlotSeries::Kind::Line);
  EXPECT_NEAR(std::log(fit.y[1] / fit.y[0]) / std::log(fit.x[1] / fit.x[0]), 0.5, 1e-9);
  EXPECT_NE(fit.label.find("0.500"), std::string::npos) << fit.label;
  // The guides have slopes 1/2 and 1 and meet the middle mean.
  for (const auto& [idx, slope] : {std::pair{2, 0.5}, std::pair{3, 1.0}}) {
    const PlotSeries& g = plots[0].spec.series[static_cast<std::size_t>(idx)];
    EXPECT_EQ(g.kind, PlotSeries::Kind::Dashed);
    EXPECT_NEAR(std::log(g.y[1] / g.y[0]) / std::log(g.x[1] / g.x[0]), slope, 1e-9);
    EXPECT_NEAR(g.y[0] * std::pow(1e-3 / g.x[0], slope), z.y[1], 1e-9 * z.y[1]);
  }
  // The contacts above isostatic: mean 100 * 3 * dnu^0.45, beta_iso = 0.45.
  EXPECT_EQ(plots[1].file, "isostatic_excess.png");
  const PlotSeries& iso = plots[1].spec.series[0];
  ASSERT_EQ(iso.x.size(), 3u);
  EXPECT_NEAR(iso.y[2], 300.0 * std::pow(1e-2, 0.45), 1e-9);
  EXPECT_NEAR(sizes[0].beta_iso.fit.exponent, 0.45, 1e-9);
  // P - P_J: linear in dnu with the mean prefactor 0.4; psi = 1.
  const PlotSeries& p = plots[2].spec.series[0];
  EXPECT_NEAR(p.y[2], 0.4 * 1e-2, 1e-12);
  EXPECT_NEAR(sizes[0].psi.fit.exponent, 1.0, 1e-9);
  // The histogram counts every seed once.
  double seeds = 0;
  for (double c : plots[3].spec.series[0].y) seeds += c;
  EXPECT_EQ(seeds, 3.0);
}

TEST(EnsemblePlots, MeansAtOrBelowZeroAreLeftOutAndCounted) {
  std::vector<MemberResult> m = {synthetic_member(1, 50, 0.83, 1.0, 0.5, 0.3),
                                 synthetic_member(2, 50, 0.84, 1.0, 0.5, 0.3)};
  for (MemberResult& r : m) r.above[0].z_rattler_free = r.z_c;  // nothing gained at the first dnu
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, {summarise(m, 20)});
  EXPECT_EQ(plots[0].spec.series[0].x.size(), 2u);
  ASSERT_EQ(plots[0].spec.notes.size(), 1u);
  EXPECT_NE(plots[0].spec.notes[0].find("1 mean(s) at or below 0"), std::string::npos);
}

TEST(EnsemblePlots, SeveralSizesAddTheJammingPointAgainstN) {
  std::vector<MemberResult> m = {synthetic_member(1, 100, 0.830, 1, 0.5, 0.3), synthetic_member(2, 100, 0.836, 1, 0.5, 0.3),
                                 synthetic_member(1, 400, 0.840, 1, 0.5, 0.3), synthetic_member(2, 400, 0.842, 1, 0.5, 0.3)};
  std::vector<MemberResult> small(m.begin(), m.begin() + 2), large(m.begin() + 2, m.end());
  const std::vector<EnsembleSummary> sizes = {summarise(small, 20), summarise(large, 20)};
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, sizes);
  ASSERT_EQ(plots.size(), 9u);
  for (std::size_t i = 0; i < plots.size(); ++i) EXPECT_EQ(plots[i].file, ensemble_plot_files()[i]);
  const PlotSeries& mean = plots[4].spec.series[0];
  EXPECT_EQ(mean.x, (std::vector<double>{100, 400}));
  EXPECT_NEAR(mean.y[0], 0.833, 1e-12);
  EXPECT_NEAR(mean.high[1] - mean.y[1], sizes[1].nu_j_sd, 1e-15);
  const PlotSeries& width = plots[5].spec.series[0];
  EXPECT_NEAR(width.y[1], sizes[1].nu_j_sd, 1e-15);
  EXPECT_NEAR(percentile({1, 2, 3, 4}, 50), 2.5, 1e-15);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
}

// moduli.png: G, B and G / B, each the mean over the seeds at each dnu; the
// summary's G fit; guides of slope 1/2 (through G) and 0 (through B).
TEST(EnsemblePlots, TheModuliAreTheSeedMeansWithGuidesOfHalfAndZero) {
  std::vector<MemberResult> m = {synthetic_member(1, 100, 0.83, 2.0, 0.5, 0.3),
                                 synthetic_member(2, 100, 0.84, 4.0, 0.5, 0.5)};
  m[0].above[0].shear_simple = -0.03;  // a negative G: kept in the mean, counted in the note
  const std::vector<EnsembleSummary> sizes = {summarise(m, 20)};
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, sizes);
  const auto it = std::find_if(plots.begin(), plots.end(), [](const EnsemblePlot& p) { return p.file == "moduli.png"; });
  ASSERT_NE(it, plots.end());
  const PlotSpec& spec = it->spec;
  ASSERT_GE(spec.series.size(), 6u);
  const PlotSeries& g = spec.series[0];
  EXPECT_EQ(g.kind, PlotSeries::Kind::Markers);
  EXPECT_NE(g.label.find("G, N = 100"), std::string::npos) << g.label;
  ASSERT_EQ(g.x.size(), 3u);
  const double g0 = 0.5 * (0.5 * (-0.03 + 0.9 * 2.0 * 1e-2) + 4.0 * 1e-2);  // the seeds' mean G at 1e-4
  EXPECT_NEAR(g.y[0], g0, 1e-12);
  EXPECT_NEAR(g.y[2], 3.0 * 0.1, 1e-12);
  // The fit line is the summary's fit of the means.
  const PlotSeries& fit = spec.series[1];
  EXPECT_EQ(fit.kind, PlotSeries::Kind::Line);
  EXPECT_NEAR(std::log(fit.y[1] / fit.y[0]) / std::log(fit.x[1] / fit.x[0]), sizes[0].shear.fit.exponent, 1e-9);
  const PlotSeries& b = spec.series[2];
  EXPECT_NE(b.label.find("B, N = 100"), std::string::npos) << b.label;
  for (double y : b.y) EXPECT_NEAR(y, 0.8, 1e-12);  // 0.4 + (0.3 + 0.5) / 2
  const PlotSeries& ratio = spec.series[3];
  EXPECT_NEAR(ratio.y[2], 0.5 * (0.2 / 0.7 + 0.4 / 0.9), 1e-12);
  const PlotSeries& half = spec.series[spec.series.size() - 2];
  const PlotSeries& flat = spec.series.back();
  EXPECT_EQ(half.kind, PlotSeries::Kind::Dashed);
  EXPECT_NEAR(std::log(half.y[1] / half.y[0]) / std::log(half.x[1] / half.x[0]), 0.5, 1e-9);
  EXPECT_EQ(flat.y[0], flat.y[1]);
  EXPECT_NEAR(flat.y[0], 0.8, 1e-12);
  bool counted = false;
  for (const std::string& n : spec.notes) counted |= n.find("1 of 6 states have G < 0") != std::string::npos;
  EXPECT_TRUE(counted);
}

// dos.png: the largest size's D(omega) at each dnu is the members' counts added
// up; omega_star.png: the pooled omega* with the summary's fit.
TEST(EnsemblePlots, TheDensityOfStatesIsPooledOverTheSeeds) {
  std::vector<MemberResult> small = {synthetic_member(1, 100, 0.83, 2.0, 0.5, 0.3)};
  std::vector<MemberResult> large = {synthetic_member(1, 400, 0.84, 2.0, 0.5, 0.3),
                                     synthetic_member(2, 400, 0.84, 3.0, 0.5, 0.3)};
  large[1].above[1].modes.count[1] += 1;  // the seeds differ
  std::vector<MemberResult> m = small;
  m.insert(m.end(), large.begin(), large.end());
  const std::vector<EnsembleSummary> sizes = {summarise(small, 20), summarise(large, 20)};
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, sizes);
  EXPECT_EQ(plots.back().file, "dos.png");
  const PlotSpec& dos = plots.back().spec;
  EXPECT_NE(dos.title.find("N = 400, 2 seeds"), std::string::npos) << dos.title;
  const DensityOfStates d = pooled_density_of_states({&large[0].above[1].modes, &large[1].above[1].modes});
  const PlotSeries& at = dos.series[1];
  EXPECT_EQ(at.kind, PlotSeries::Kind::Line);
  std::vector<double> y;
  for (std::size_t k = 0; k < d.density.size(); ++k)
    if (d.count[k] > 0) y.push_back(d.density[k]);
  EXPECT_EQ(at.y, y);
  // A dashed line at each dnu's pooled omega*.
  const PlotSeries& star = dos.series[3 + 1];
  EXPECT_EQ(star.kind, PlotSeries::Kind::Dashed);
  EXPECT_EQ(star.x[0], sizes[1].omega_star_pooled.y[1]);
  const auto w = std::find_if(plots.begin(), plots.end(), [](const EnsemblePlot& p) { return p.file == "omega_star.png"; });
  ASSERT_NE(w, plots.end());
  const PlotSeries& pooled = w->spec.series[0];
  ASSERT_EQ(pooled.y.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(pooled.y[k], sizes[0].omega_star_pooled.y[k]);
    EXPECT_NEAR(std::log(pooled.y[k] / (0.15 * std::sqrt(pooled.x[k]))), 0.0, 0.29);  // within a bin
  }
  EXPECT_NEAR(sizes[0].omega_star.fit.exponent, 0.5, 0.1);
}

// The PNGs as written: not blank, the markers' colour where the frame puts them.
TEST(RenderPixels, EnsemblePlotPngsShowTheirMarkers) {
  std::vector<MemberResult> m = {synthetic_member(1, 100, 0.83, 2.0, 0.5, 0.3),
                                 synthetic_member(2, 100, 0.84, 4.0, 0.5, 0.5)};
  const std::vector<EnsemblePlot> plots = ensemble_plots(m, {summarise(m, 20)});
  const std::filesystem::path dir = granular::render::testing::output_dir() / "ensemble_plots";
  std::filesystem::create_directories(dir);
  write_ensemble_plots(dir.string(), plots, 640, 480);
  for (const EnsemblePlot& p : plots) {
    const Image img = read_png((dir / p.file).string());
    ASSERT_EQ(img.width, 640);
    std::size_t lit = 0;
    const Style st;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto c = at(img, x, y);
        lit += !close(c, rgb(st.background), 3) && !close(c, rgb(st.cell), 3);
      }
    EXPECT_GT(lit, 2000u) << p.file << " is nearly blank";
    const PlotSeries& s = p.spec.series[0];
    if (s.kind != PlotSeries::Kind::Markers) continue;
    const PlotFrame f = png_layout(p.spec, 640, 480).frame;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      const auto q = f.to_pixel(s.x[i], s.y[i]);
      EXPECT_TRUE(close(at_layout(img, q), rgb(s.colour), 60)) << p.file << " marker " << i;
    }
  }
}

}  // namespace
