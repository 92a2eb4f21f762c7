#include "render/draw_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "render/dense_layer.hpp"
#include "render/painter.hpp"
#include "render/periodic.hpp"
#include "render/ticks.hpp"

namespace granular::render {

int font_scale_for(int width, int height) {
  return std::max(1, static_cast<int>(std::min(std::lround(height / 540.0), std::lround(width / 960.0))));
}

const char* to_string(ColorBy c) {
  switch (c) {
    case ColorBy::None: return "none";
    case ColorBy::Contacts: return "contacts";
    case ColorBy::Rattlers: return "rattlers";
    case ColorBy::Force: return "force";
    case ColorBy::Photoelastic: return "photoelastic";
  }
  return "?";
}

ForceScale ForceScale::parse(const std::string& text) {
  ForceScale f;
  if (text == "auto" || text == "max") return f;
  auto number = [&](const std::string& t, double& out) {
    std::size_t used = 0;
    try {
      out = std::stod(t, &used);
    } catch (const std::exception&) {
      return false;
    }
    return used == t.size() && std::isfinite(out);
  };
  if (text.size() > 1 && (text[0] == 'p' || text[0] == 'P')) {
    double p = 0;
    if (!number(text.substr(1), p) || !(p > 0 && p <= 100))
      throw std::invalid_argument("--force-scale " + text + ": a percentile is p followed by a number in (0, 100], e.g. p95");
    f.mode = p == 100 ? Mode::Max : Mode::Percentile;
    f.value = p;
    return f;
  }
  double v = 0;
  if (!number(text, v) || !(v > 0))
    throw std::invalid_argument("--force-scale " + text +
                                ": give auto (the largest force), pNN (a percentile, e.g. p95) or a force > 0");
  f.mode = Mode::Fixed;
  f.value = v;
  return f;
}

double ForceScale::resolve(const Snapshot& s) const {
  double scale = 0;
  switch (mode) {
    case Mode::Fixed: scale = value; break;
    case Mode::Max:
      scale = s.max_force;
      if (!(scale > 0))
        for (const auto& c : s.contacts) scale = std::max(scale, static_cast<double>(std::abs(c.force)));
      break;
    case Mode::Percentile: {
      std::vector<float> f;
      f.reserve(s.contacts.size());
      for (const auto& c : s.contacts) f.push_back(std::abs(c.force));
      if (!f.empty()) {
        const auto k = static_cast<std::size_t>(std::ceil(value / 100.0 * f.size())) - 1;
        const auto nth = f.begin() + static_cast<std::ptrdiff_t>(std::min(k, f.size() - 1));
        std::nth_element(f.begin(), nth, f.end());
        scale = *nth;
      }
      break;
    }
  }
  return scale > 0 ? scale : 1.0;  // no contacts: any scale draws nothing wrong
}

std::string status_line(const Snapshot& s) {
  std::string out = fmt::format("\xCE\xBD = {:.3f}   Z = {:.2f}", s.nu, s.z);
  if (!s.rattler.empty()) out += fmt::format("   Z (rattler-free) = {:.2f}", s.z_rattler_free);
  return out + fmt::format("   p = {:.3g}   step {}", s.pressure, s.step);
}

namespace {

constexpr int kGlyphAdvance = 7;  // ProggyClean is monospaced: 7 px at 13 px

Layout fit(const Snapshot& s, const RenderOptions& o, int width, int height) {
  Layout L;
  const double w = width, h = height;
  L.font_scale = font_scale_for(width, height);
  const double k = L.font_scale, line = 13.0 * k;
  const double margin = std::max(4.0, std::round(0.02 * std::min(w, h)));
  if (o.text) {
    // Wrap at the wide gaps between quantities (the font is monospaced).
    const auto max_chars = static_cast<std::size_t>(std::max(1.0, (w - 2 * margin) / (kGlyphAdvance * k)));
    std::vector<std::string> parts;
    if (!o.title.empty()) parts.push_back(o.title);
    auto split = [](const std::string& text, std::vector<std::string>& out) {
      for (std::size_t p = 0; p <= text.size();) {
        const std::size_t q = std::min(text.find("   ", p), text.size());
        out.push_back(text.substr(p, q - p));
        p = q + 3;
      }
    };
    split(status_line(s), parts);
    auto wrap = [&](const std::vector<std::string>& pieces, bool new_line) {
      for (std::size_t i = 0; i < pieces.size(); ++i) {
        const std::size_t chars = decode_utf8(pieces[i]).size();
        if (!L.text_lines.empty() && !(new_line && i == 0) &&
            decode_utf8(L.text_lines.back()).size() + 3 + chars <= max_chars)
          L.text_lines.back() += "   " + pieces[i];
        else
          L.text_lines.push_back(pieces[i]);
      }
    };
    wrap(parts, false);
    if (!o.note.empty()) {  // its own line(s), under the status
      std::vector<std::string> note;
      split(o.note, note);
      wrap(note, true);
    }
  }
  const int lines = o.text ? static_cast<int>(L.text_lines.size()) + (o.color_by != ColorBy::None ? 1 : 0) : 0;
  double top = h - margin;
  if (lines > 0) {
    L.text_band = {margin, top - lines * std::round(line * 1.3), w - margin, top};
    top = L.text_band.y0 - std::round(0.5 * margin);
  }
  double right = w - margin;
  const double bar_w = 12.0 * k, label_w = 9.0 * kGlyphAdvance * k, gap = 7.0 * k;
  // Every colouring has its legend: grains coloured by their net force get a
  // bar of their own beside the contacts' (#30 item 10: its scale was only in
  // the caption, the one bar showing contact |F|).
  const int bars = o.colour_bar ? (o.color_by == ColorBy::Force ? 2 : 1) : 0;
  const double bar_group = margin + bar_w + gap + label_w;
  right -= bars * bar_group;
  L.cell_region = {margin, margin, std::max(margin + 1.0, right), std::max(margin + 1.0, top)};

  L.cell_x0 = 0;
  L.cell_x1 = s.width > 0 ? s.width : 1.0;
  if (s.periodic_y) {
    L.cell_y0 = 0;
    L.cell_y1 = s.height > 0 ? s.height : 1.0;
  } else {
    L.cell_y0 = s.y_bottom - s.wall_radius;
    L.cell_y1 = s.y_top + s.wall_radius;
    if (!(L.cell_y1 > L.cell_y0)) L.cell_y1 = L.cell_y0 + 1.0;
  }
  const double ww = L.cell_x1 - L.cell_x0, wh = L.cell_y1 - L.cell_y0;
  const PixelRect& r = L.cell_region;
  L.view.scale = std::max(1e-6, std::min(r.width() / ww, r.height() / wh));
  L.view.origin_x = 0.5 * (L.cell_x0 + L.cell_x1) - 0.5 * (r.x0 + r.x1) / L.view.scale;
  L.view.origin_y = 0.5 * (L.cell_y0 + L.cell_y1) - 0.5 * (r.y0 + r.y1) / L.view.scale;
  if (o.colour_bar) {
    // The bar stands just right of the drawn cell, as tall as it less room for the
    // title; cell and bar together are centred.
    const double cx0 = (L.cell_x0 - L.view.origin_x) * L.view.scale;
    const double cx1 = (L.cell_x1 - L.view.origin_x) * L.view.scale;
    const double group = (cx1 - cx0) + bars * bar_group;
    const double shift = std::round(std::max(margin, 0.5 * (w - group)) - cx0);
    L.view.origin_x -= shift / L.view.scale;
    L.cell_region.x0 += shift;
    L.cell_region.x1 += shift;
    const double cy0 = (L.cell_y0 - L.view.origin_y) * L.view.scale;
    const double cy1 = (L.cell_y1 - L.view.origin_y) * L.view.scale;
    const double x0 = std::round(cx1 + shift + margin);
    L.colour_bar = {x0, std::round(cy0), x0 + bar_w, std::round(std::max(cy0 + 1.0, cy1 - 2.2 * line))};
    if (bars == 2) {
      const double g0 = std::round(x0 + bar_group);
      L.grain_bar = {g0, L.colour_bar.y0, g0 + bar_w, L.colour_bar.y1};
    }
  }
  return L;
}

}  // namespace

Layout make_layout(const Snapshot& s, const RenderOptions& options, int width, int height) {
  return fit(s, options, width, height);
}

namespace {

// The steps of build_draw_list, in drawing order; each fills its part of the list.
class Builder {
 public:
  Builder(DrawList& list, const Snapshot& s, const RenderOptions& o, const Style& st, const FontAtlas& font)
      : list_(list), s_(s), o_(o), st_(st), cmap_(colormap(o.colormap)), paint_{list, font}, font_(font) {}

  // world -> NDC for the grains and contacts, pixel -> NDC for the overlay, and
  // the visible rectangle in world units (everything else is culled).
  void transforms() {
    const View& v = list_.view;
    const double w = list_.width, h = list_.height;
    list_.world_to_ndc = {static_cast<float>(2.0 * v.scale / w), static_cast<float>(2.0 * v.scale / h),
                          static_cast<float>(-2.0 * v.origin_x * v.scale / w - 1.0),
                          static_cast<float>(-2.0 * v.origin_y * v.scale / h - 1.0)};
    list_.pixel_to_ndc = {2.0f / list_.width, 2.0f / list_.height, -1.0f, -1.0f};
    unit_per_px_ = 1.0 / v.scale;
    vis_x0_ = v.origin_x, vis_x1_ = v.origin_x + w * unit_per_px_;
    vis_y0_ = v.origin_y, vis_y1_ = v.origin_y + h * unit_per_px_;
    force_scale_ = o_.force_scale.resolve(s_);
    list_.stats.force_scale = force_scale_;
  }

  void cell_background() {
    const Layout& L = list_.layout;
    const auto a = list_.view.to_pixel(L.cell_x0, L.cell_y0), b = list_.view.to_pixel(L.cell_x1, L.cell_y1);
    paint_.rect(list_.background, a[0], a[1], b[0], b[1], st_.cell);
  }

  void grains() {
    const int n = static_cast<int>(s_.x.size());
    if (o_.color_by == ColorBy::Force)
      for (int i = 0; i < std::min<int>(s_.n_free, static_cast<int>(s_.force_sum.size())); ++i)
        max_force_sum_ = std::max(max_force_sum_, s_.force_sum[i]);
    list_.disks.reserve(static_cast<std::size_t>(n) + n / 8);
    const bool photo = o_.color_by == ColorBy::Photoelastic;
    if (photo) photo_loads();
    double sum_r = 0;
    for (int i = 0; i < n; ++i) {
      const double x = s_.x[i], y = s_.y[i], r = s_.radius[i];
      if (i < s_.n_free) sum_r += r;
      if (photo && i < s_.n_free) {
        for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
          PhotoInstance p = loads_[static_cast<std::size_t>(i)];
          p.x = static_cast<float>(x + sx), p.y = static_cast<float>(y + sy), p.r = static_cast<float>(r);
          p.fringes = st_.photo_fringes;
          list_.photo.push_back(p);
        });
        continue;
      }
      const Rgb8 c = grain_colour(i);
      const bool faint = o_.dim_rattlers && i < static_cast<int>(s_.rattler.size()) && s_.rattler[i];
      for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
        DiskInstance d{static_cast<float>(x + sx), static_cast<float>(y + sy), static_cast<float>(r), {}};
        put_rgba(d.rgba, c, faint ? 70 : 255);
        list_.disks.push_back(d);
      });
    }
    mean_radius_ = s_.n_free > 0 ? sum_r / s_.n_free : 0.5;
    list_.stats.disks = list_.disks.size() + list_.photo.size();
  }

  // The cell's periodic sides (pixels), within the framebuffer: each side of a
  // seam shows its half of a grain that crosses it.
  void scissor() {
    const View& v = list_.view;
    const auto a = v.to_pixel(0.0, s_.periodic_y ? 0.0 : vis_y0_);
    const auto b = v.to_pixel(s_.width, s_.periodic_y ? s_.height : vis_y1_);
    const int x0 = std::clamp(static_cast<int>(std::floor(a[0])), 0, list_.width);
    const int x1 = std::clamp(static_cast<int>(std::ceil(b[0])), 0, list_.width);
    const int y0 = std::clamp(static_cast<int>(std::floor(a[1])), 0, list_.height);
    const int y1 = std::clamp(static_cast<int>(std::ceil(b[1])), 0, list_.height);
    list_.scissor = {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
  }

  // Weakest first, so that the chains lie on top. When grains are drawn a few
  // pixels across (a 10^5 packing in a window), most contacts sit at the one-pixel
  // floor; those are lines for the dense layer, drawn before the capsules, which
  // keeps the order since width grows with force.
  void contacts() {
    if (o_.color_by == ColorBy::Photoelastic) return;  // the fringes show the loads
    const std::size_t nc = s_.contacts.size();
    // Sort (force, index) pairs, not indices through the contacts: a tenth of the
    // frame at 10^5 grains went to the indirect compare.
    std::vector<std::pair<float, std::uint32_t>> order(nc);
    for (std::uint32_t k = 0; k < nc; ++k) order[k] = {std::abs(s_.contacts[k].force), k};
    std::sort(order.begin(), order.end());
    const double hw0 = st_.min_half_width * mean_radius_, hw1 = max_half_width();
    const double floor = st_.colormap_floor;
    const double one_px = 0.5 * unit_per_px_;  // the half-width of a one-pixel line
    const bool lines = dense();
    list_.segments.reserve(nc + nc / 8);
    if (lines) list_.lines.reserve(nc + nc / 8);
    for (const auto& [force, k] : order) {
      const SnapshotContact& c = s_.contacts[k];
      const double t = std::min(1.0, force / force_scale_);
      const double hw_force = hw0 + (hw1 - hw0) * t;
      const double hw = std::max(hw_force, one_px);  // never thinner than a pixel
      std::vector<SegmentInstance>& out = lines && hw_force <= one_px ? list_.lines : list_.segments;
      const double bx0 = std::min(c.xi, c.xj) - hw, bx1 = std::max(c.xi, c.xj) + hw;
      const double by0 = std::min(c.yi, c.yj) - hw, by1 = std::max(c.yi, c.yj) + hw;
      for_images(bx0, by0, bx1, by1, [&](double sx, double sy) {
        out.push_back({static_cast<float>(c.xi + sx), static_cast<float>(c.yi + sy), static_cast<float>(c.xj + sx),
                       static_cast<float>(c.yj + sy), static_cast<float>(floor + (1.0 - floor) * t),
                       static_cast<float>(hw)});
      });
    }
    list_.stats.dense_lines = list_.lines.size();
    list_.stats.contacts = list_.segments.size() + list_.lines.size();
  }

  // Small grains: the disks and the lines contacts() set aside, into one image.
  void dense_layer() {
    if (dense()) rasterise_dense_layer(list_);
  }

  // The picked grain.
  void marks() {
    auto mark = [&](double x, double y, double r, std::uint8_t alpha) {
      for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
        DiskInstance d{static_cast<float>(x + sx), static_cast<float>(y + sy), static_cast<float>(r), {}};
        put_rgba(d.rgba, st_.highlight, alpha);
        list_.marks.push_back(d);
      });
    };
    const int g = o_.highlight_grain;
    if (g >= 0 && g < static_cast<int>(s_.x.size())) mark(s_.x[g], s_.y[g], s_.radius[g], 90);
  }

  // Around the cell and its walls: the lines cross no grain centre.
  void outline() {
    const Layout& L = list_.layout;
    const auto a = list_.view.to_pixel(L.cell_x0, L.cell_y0);
    const auto b = list_.view.to_pixel(L.cell_x1, L.cell_y1);
    const double t = L.font_scale;  // line thickness
    const std::uint8_t alpha = 150;
    paint_.rect(a[0] - t / 2, a[1] - t / 2, b[0] + t / 2, a[1] + t / 2, st_.outline, alpha);
    paint_.rect(a[0] - t / 2, b[1] - t / 2, b[0] + t / 2, b[1] + t / 2, st_.outline, alpha);
    paint_.rect(a[0] - t / 2, a[1] + t / 2, a[0] + t / 2, b[1] - t / 2, st_.outline, alpha);
    paint_.rect(b[0] - t / 2, a[1] + t / 2, b[0] + t / 2, b[1] - t / 2, st_.outline, alpha);
  }

  void colour_bar() {
    // Photoelastic grains are their own force scale: no contacts, no colour bar.
    if (!o_.colour_bar || o_.color_by == ColorBy::Photoelastic) return;
    // The contacts: the part of the map they use (Style::colormap_floor up).
    const int first = static_cast<int>(std::lround(st_.colormap_floor * (Colormap::kEntries - 1)));
    std::string title = "|F|";
    if (o_.force_scale.mode == ForceScale::Mode::Percentile) title += fmt::format(" (p{:g})", o_.force_scale.value);
    draw_bar(list_.layout.colour_bar, first, false, force_scale_, title);
    // The grains' net force: the whole map, dimmed as the grains are.
    if (o_.color_by == ColorBy::Force) draw_bar(list_.layout.grain_bar, 0, true, max_force_sum_, "net |F|");
  }

  // A colour bar from map entry `first` up (dimmed to 3/4: the grains' colours),
  // ticks at nice values from 0 and one at `scale` itself (the top), the title above.
  void draw_bar(const PixelRect& bar, int first, bool dimmed, double scale, const std::string& title) {
    if (bar.height() <= 2) return;
    const double k = list_.layout.font_scale, line = font_.line_height();
    const int entries = Colormap::kEntries - first;
    for (int i = 0; i < entries; ++i) {
      const double y0 = bar.y0 + bar.height() * i / entries;
      const double y1 = bar.y0 + bar.height() * (i + 1) / entries;
      Rgb8 c = cmap_.entries()[first + i];
      if (dimmed)
        c = {static_cast<std::uint8_t>(c.r * 3 / 4), static_cast<std::uint8_t>(c.g * 3 / 4),
             static_cast<std::uint8_t>(c.b * 3 / 4)};
      paint_.rect(bar.x0, y0, bar.x1, y1, c);
    }
    std::vector<std::pair<double, std::string>> ticks;
    if (scale > 0) {
      const double step = tick_step(scale);
      for (int i = 0; i * step <= scale * (1 + 1e-9); ++i) ticks.emplace_back(i * step, tick_label(i * step, step));
      const double px_per_unit = bar.height() / scale;
      if (!ticks.empty() && (scale - ticks.back().first) * px_per_unit < 1.1 * line) ticks.pop_back();
      ticks.emplace_back(scale, fmt::format("{:.3g}", scale));
    } else {
      ticks.emplace_back(0.0, "0");  // no force yet: the bar's foot only
    }
    for (const auto& [value, label] : ticks) {
      const double y = std::round(bar.y0 + (scale > 0 ? value / scale : 0.0) * bar.height());
      // A notch across the bar, and the label clear of it (a dash beside a number reads as a minus).
      if (y - bar.y0 > 2 * k && bar.y1 - y > 2 * k)  // the ends need none
        paint_.rect(bar.x0, y - std::floor(k / 2), bar.x1, y - std::floor(k / 2) + k, st_.background, 200);
      paint_.text(label, bar.x1 + 5 * k, y + std::round(0.5 * line), st_.text);
    }
    paint_.text(title, bar.x0, bar.y1 + 2.0 * line, st_.text);
  }

  // The status and note lines, then the legend of the grain colouring.
  void text() {
    const Layout& L = list_.layout;
    if (!o_.text || L.text_band.height() <= 0) return;
    const double line = font_.line_height();
    double top = L.text_band.y1;
    for (const std::string& text_line : L.text_lines) {
      paint_.text(text_line, L.text_band.x0, top, st_.text);
      top -= std::round(line * 1.3);
    }
    if (o_.color_by != ColorBy::None) legend(top);
  }

 private:
  void legend(double top) {
    const double k = list_.layout.font_scale, line = font_.line_height();
    const double sw = std::round(0.8 * line);  // swatch
    auto swatch = [&](double x, Rgb8 c) {
      paint_.rect(x, top - line + std::round(0.1 * line), x + sw, top - line + std::round(0.1 * line) + sw, c);
      return x + sw + 3 * k;
    };
    double x = list_.layout.text_band.x0;
    if (o_.color_by == ColorBy::Contacts) {
      x = paint_.text("grains by contact count:  ", x, top, st_.text);
      for (std::size_t i = 0; i < st_.by_contacts.size(); ++i) {
        x = swatch(x, st_.by_contacts[i]);
        x = paint_.text(fmt::format("{}{}", i, i + 1 < st_.by_contacts.size() ? "  " : "+"), x, top, st_.text);
      }
    } else if (o_.color_by == ColorBy::Rattlers) {
      if (s_.rattler.empty()) {
        paint_.text("grains by rattler status: not in this snapshot", x, top, st_.text);
      } else {
        x = paint_.text("grains:  ", x, top, st_.text);
        x = swatch(x, st_.rattler);
        x = paint_.text("rattler (< 3 contacts, removed repeatedly)    ", x, top, st_.text);
        x = swatch(x, st_.non_rattler);
        paint_.text("backbone", x, top, st_.text);
      }
    } else if (o_.color_by == ColorBy::Photoelastic) {
      paint_.text(fmt::format("photoelastic grains, crossed circular polarisers: fringe order {:.3g} (sigma1 - sigma2) "
                              "D / {:.3g}",
                              static_cast<double>(st_.photo_fringes), force_scale_),
                  x, top, st_.text);
    } else {
      paint_.text("grains by |net contact force|: the bar net |F|", x, top, st_.text);  // its scale is on the bar
    }
  }

  Rgb8 grain_colour(int i) const {
    if (i >= s_.n_free) return st_.wall_grain;
    switch (o_.color_by) {
      case ColorBy::None: break;
      case ColorBy::Photoelastic: break;  // drawn as PhotoInstance, not from a colour
      case ColorBy::Contacts:
        if (i < static_cast<int>(s_.contact_count.size()))
          return st_.by_contacts[std::min<std::size_t>(s_.contact_count[i], st_.by_contacts.size() - 1)];
        break;
      case ColorBy::Rattlers:
        if (i < static_cast<int>(s_.rattler.size())) return s_.rattler[i] ? st_.rattler : st_.non_rattler;
        break;
      case ColorBy::Force:
        if (i < static_cast<int>(s_.force_sum.size()) && max_force_sum_ > 0) {
          const Rgb8 c = cmap_.at(s_.force_sum[i] / max_force_sum_);  // dimmed, so contacts stand out
          return {static_cast<std::uint8_t>(c.r * 3 / 4), static_cast<std::uint8_t>(c.g * 3 / 4),
                  static_cast<std::uint8_t>(c.b * 3 / 4)};
        }
        break;
    }
    return st_.free_grain;
  }

  double max_half_width() const { return st_.max_half_width * mean_radius_; }
  // Grains small enough for the dense layer (dense_layer.hpp).
  bool dense() const {
    return o_.dense_layer && o_.color_by != ColorBy::Photoelastic &&
           2.0 * mean_radius_ <= kDenseGrainPixels * unit_per_px_;
  }

  // Each free grain's strongest normal loads: a contact pushes on i at the point
  // towards j and on j at the point towards i (j's centre as seen from i).
  void photo_loads() {
    loads_.assign(static_cast<std::size_t>(s_.n_free), PhotoInstance{});
    auto add = [&](int g, double angle, double f) {
      if (g < 0 || g >= s_.n_free || !(f > 0.0)) return;
      PhotoInstance& p = loads_[static_cast<std::size_t>(g)];
      int k = kPhotoLoads - 1;  // the weakest slot, replaced when this load is stronger
      for (int m = 0; m < kPhotoLoads; ++m)
        if (p.load[m][1] < p.load[k][1]) k = m;
      if (f <= p.load[k][1]) return;
      p.load[k][0] = static_cast<float>(angle);
      p.load[k][1] = static_cast<float>(f);
    };
    for (const SnapshotContact& c : s_.contacts) {
      const double a = std::atan2(c.yj - c.yi, c.xj - c.xi), f = c.force / force_scale_;
      add(c.i, a, f);
      add(c.j, a + std::acos(-1.0), f);
    }
  }

  // Each periodic image of a primitive with bounding box b that meets the view.
  template <class Emit>
  void for_images(double bx0, double by0, double bx1, double by1, Emit&& emit) {
    const Periodicity cell{s_.width, s_.periodic_y, s_.height};
    for_each_image(cell, bx0, by0, bx1, by1, [&](double sx, double sy) {
      if (bx1 + sx < vis_x0_ || bx0 + sx > vis_x1_ || by1 + sy < vis_y0_ || by0 + sy > vis_y1_) {
        ++list_.stats.culled;
        return;
      }
      emit(sx, sy);
    });
  }

  DrawList& list_;
  const Snapshot& s_;
  const RenderOptions& o_;
  const Style& st_;
  const Colormap& cmap_;
  Painter paint_;
  const FontAtlas& font_;
  double unit_per_px_ = 1, vis_x0_ = 0, vis_x1_ = 0, vis_y0_ = 0, vis_y1_ = 0;
  double force_scale_ = 1, mean_radius_ = 0.5;
  float max_force_sum_ = 0;
  std::vector<PhotoInstance> loads_;  // per free grain (photo_loads)
};

}  // namespace

DrawList build_draw_list(const Snapshot& s, const RenderOptions& o, const Style& st, int width, int height,
                         const std::optional<View>& view_override, const FontAtlas& font) {
  DrawList list;
  list.width = width;
  list.height = height;
  list.colormap = o.colormap;
  list.layout = fit(s, o, width, height);
  list.font_scale = list.layout.font_scale;
  list.view = view_override ? *view_override : list.layout.view;
  Builder b(list, s, o, st, font);  // throws std::invalid_argument for a bad colour map name
  b.transforms();
  b.cell_background();
  b.grains();
  b.scissor();
  b.contacts();
  b.dense_layer();
  b.marks();
  b.outline();
  b.colour_bar();
  b.text();
  list.stats.quads = list.background.size() + list.overlay.size();
  list.stats.glyphs = list.glyphs.size();
  return list;
}

}  // namespace granular::render
