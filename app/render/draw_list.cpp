#include "render/draw_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "render/periodic.hpp"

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
  char buf[256];
  int n = std::snprintf(buf, sizeof buf, "\xCE\xBD = %.3f   Z = %.2f", s.nu, s.z);
  if (!s.rattler.empty()) n += std::snprintf(buf + n, sizeof buf - n, "   Z (rattler-free) = %.2f", s.z_rattler_free);
  std::snprintf(buf + n, sizeof buf - n, "   p = %.3g   step %lld", s.pressure, s.step);
  return buf;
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
  if (o.colour_bar) right -= margin + bar_w + gap + label_w;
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
    const double group = (cx1 - cx0) + margin + bar_w + gap + label_w;
    const double shift = std::round(std::max(margin, 0.5 * (w - group)) - cx0);
    L.view.origin_x -= shift / L.view.scale;
    L.cell_region.x0 += shift;
    L.cell_region.x1 += shift;
    const double cy0 = (L.cell_y0 - L.view.origin_y) * L.view.scale;
    const double cy1 = (L.cell_y1 - L.view.origin_y) * L.view.scale;
    const double x0 = std::round(cx1 + shift + margin);
    L.colour_bar = {x0, std::round(cy0), x0 + bar_w, std::round(std::max(cy0 + 1.0, cy1 - 2.2 * line))};
  }
  return L;
}

// Nice tick step for [0, top]: 1, 2 or 5 times a power of ten, about 5 ticks.
double tick_step(double top) {
  const double raw = top / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  char buf[32];
  const int decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (v == 0)
    std::snprintf(buf, sizeof buf, "0");
  else if (step >= 1e-4 && v < 1e6)
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, decimals), v);
  else
    std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

}  // namespace

Layout make_layout(const Snapshot& s, const RenderOptions& options, int width, int height) {
  return fit(s, options, width, height);
}

namespace {

void put_rgba(std::uint8_t* out, Rgb8 c, std::uint8_t a = 255) {
  out[0] = c.r;
  out[1] = c.g;
  out[2] = c.b;
  out[3] = a;
}

// Pixel-space pieces: rectangles and text into the list's overlay and glyphs.
struct Painter {
  DrawList& list;
  const FontAtlas& font;
  void rect(std::vector<QuadInstance>& into, double x0, double y0, double x1, double y1, Rgb8 c,
            std::uint8_t a = 255) {
    QuadInstance q{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                   0, 0, 0, 0, {}};
    put_rgba(q.rgba, c, a);
    into.push_back(q);
  }
  void rect(double x0, double y0, double x1, double y1, Rgb8 c, std::uint8_t a = 255) {
    rect(list.overlay, x0, y0, x1, y1, c, a);
  }
  // Text with its line's top at `top` (pixels, y up); returns the pen's end.
  double text(std::string_view utf8, double x, double top, Rgb8 c) {
    double pen = std::round(x);
    top = std::round(top);
    for (char32_t ch : decode_utf8(utf8)) {
      const Glyph g = font.glyph(ch);
      if (g.visible) {
        QuadInstance q{static_cast<float>(pen + g.x0), static_cast<float>(top - g.y1),
                       static_cast<float>(pen + g.x1), static_cast<float>(top - g.y0),
                       g.u0, g.v1, g.u1, g.v0, {}};
        put_rgba(q.rgba, c);
        list.glyphs.push_back(q);
      }
      pen += g.advance;
    }
    return pen;
  }
};

}  // namespace

DrawList build_draw_list(const Snapshot& s, const RenderOptions& o, const Style& st, int width, int height,
                         const std::optional<View>& view_override, const FontAtlas& font) {
  DrawList list;
  list.width = width;
  list.height = height;
  list.colormap = o.colormap;
  FrameStats& stats = list.stats;
  const Colormap& cmap = colormap(o.colormap);  // throws std::invalid_argument for a bad name
  list.layout = fit(s, o, width, height);
  const Layout& L = list.layout;
  list.font_scale = L.font_scale;
  const View v = view_override ? *view_override : L.view;
  list.view = v;
  const double scale = v.scale, unit_per_px = 1.0 / v.scale;
  const double force_scale = o.force_scale.resolve(s);
  stats.force_scale = force_scale;
  Painter paint{list, font};

  // world -> NDC, and the pixel -> NDC transform for the overlay.
  list.world_to_ndc = {static_cast<float>(2.0 * scale / width), static_cast<float>(2.0 * scale / height),
                       static_cast<float>(-2.0 * v.origin_x * scale / width - 1.0),
                       static_cast<float>(-2.0 * v.origin_y * scale / height - 1.0)};
  list.pixel_to_ndc = {2.0f / width, 2.0f / height, -1.0f, -1.0f};
  // What is on screen, in world units: everything else is culled.
  const double vis_x0 = v.origin_x, vis_x1 = v.origin_x + width * unit_per_px;
  const double vis_y0 = v.origin_y, vis_y1 = v.origin_y + height * unit_per_px;
  const Periodicity cell{s.width, s.periodic_y, s.height};
  // Each image of a primitive with bounding box b that meets the cell and the view.
  auto for_images = [&](double bx0, double by0, double bx1, double by1, auto&& emit) {
    for_each_image(cell, bx0, by0, bx1, by1, [&](double sx, double sy) {
      if (bx1 + sx < vis_x0 || bx0 + sx > vis_x1 || by1 + sy < vis_y0 || by0 + sy > vis_y1) {
        ++stats.culled;
        return;
      }
      emit(sx, sy);
    });
  };

  // --- the cell's background
  {
    const auto a = v.to_pixel(L.cell_x0, L.cell_y0), b = v.to_pixel(L.cell_x1, L.cell_y1);
    paint.rect(list.background, a[0], a[1], b[0], b[1], st.cell);
  }

  // --- grains
  const int n = static_cast<int>(s.x.size());
  float max_force_sum = 0;
  if (o.color_by == ColorBy::Force)
    for (int i = 0; i < std::min<int>(s.n_free, static_cast<int>(s.force_sum.size())); ++i)
      max_force_sum = std::max(max_force_sum, s.force_sum[i]);
  auto grain_colour = [&](int i) -> Rgb8 {
    if (i >= s.n_free) return st.wall_grain;
    switch (o.color_by) {
      case ColorBy::None: break;
      case ColorBy::Contacts:
        if (i < static_cast<int>(s.contact_count.size()))
          return st.by_contacts[std::min<std::size_t>(s.contact_count[i], st.by_contacts.size() - 1)];
        break;
      case ColorBy::Rattlers:
        if (i < static_cast<int>(s.rattler.size())) return s.rattler[i] ? st.rattler : st.non_rattler;
        break;
      case ColorBy::Force:
        if (i < static_cast<int>(s.force_sum.size()) && max_force_sum > 0) {
          const Rgb8 c = cmap.at(s.force_sum[i] / max_force_sum);
          return {static_cast<std::uint8_t>(c.r * 3 / 4), static_cast<std::uint8_t>(c.g * 3 / 4),
                  static_cast<std::uint8_t>(c.b * 3 / 4)};
        }
        break;
    }
    return st.free_grain;
  };
  list.disks.reserve(static_cast<std::size_t>(n) + n / 8);
  double mean_radius = 0;
  for (int i = 0; i < n; ++i) {
    const double x = s.x[i], y = s.y[i], r = s.radius[i];
    if (i < s.n_free) mean_radius += r;
    const Rgb8 c = grain_colour(i);
    const bool faint = o.dim_rattlers && i < static_cast<int>(s.rattler.size()) && s.rattler[i];
    for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
      DiskInstance d{static_cast<float>(x + sx), static_cast<float>(y + sy), static_cast<float>(r), {}};
      put_rgba(d.rgba, c, faint ? 70 : 255);
      list.disks.push_back(d);
    });
  }
  mean_radius = s.n_free > 0 ? mean_radius / s.n_free : 0.5;
  stats.disks = list.disks.size();

  // Scissor to the cell's periodic sides (pixels), within the framebuffer.
  {
    const auto a = v.to_pixel(0.0, s.periodic_y ? 0.0 : vis_y0);
    const auto b = v.to_pixel(s.width, s.periodic_y ? s.height : vis_y1);
    const int x0 = std::clamp(static_cast<int>(std::floor(a[0])), 0, width);
    const int x1 = std::clamp(static_cast<int>(std::ceil(b[0])), 0, width);
    const int y0 = std::clamp(static_cast<int>(std::floor(a[1])), 0, height);
    const int y1 = std::clamp(static_cast<int>(std::ceil(b[1])), 0, height);
    list.scissor = {x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0)};
  }

  // --- contacts, weakest first so that chains lie on top
  const std::size_t nc = s.contacts.size();
  std::vector<std::uint32_t> order(nc);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const float fa = std::abs(s.contacts[a].force), fb = std::abs(s.contacts[b].force);
    return fa < fb || (fa == fb && a < b);
  });
  list.segments.reserve(nc + nc / 8);
  const double hw0 = st.min_half_width * mean_radius, hw1 = st.max_half_width * mean_radius;
  const double floor = st.colormap_floor;
  for (std::uint32_t k : order) {
    const SnapshotContact& c = s.contacts[k];
    const double t = std::min(1.0, std::abs(c.force) / force_scale);
    const double hw = std::max(hw0 + (hw1 - hw0) * t, 0.5 * unit_per_px);
    const double bx0 = std::min(c.xi, c.xj) - hw, bx1 = std::max(c.xi, c.xj) + hw;
    const double by0 = std::min(c.yi, c.yj) - hw, by1 = std::max(c.yi, c.yj) + hw;
    for_images(bx0, by0, bx1, by1, [&](double sx, double sy) {
      list.segments.push_back({static_cast<float>(c.xi + sx), static_cast<float>(c.yi + sy),
                               static_cast<float>(c.xj + sx), static_cast<float>(c.yj + sy),
                               static_cast<float>(floor + (1.0 - floor) * t), static_cast<float>(hw)});
    });
  }
  stats.contacts = list.segments.size();

  // --- marks: the picked grain, and the picked contact as a row of dots
  auto mark = [&](double x, double y, double r, std::uint8_t alpha) {
    for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
      DiskInstance d{static_cast<float>(x + sx), static_cast<float>(y + sy), static_cast<float>(r), {}};
      put_rgba(d.rgba, st.highlight, alpha);
      list.marks.push_back(d);
    });
  };
  if (o.highlight_grain >= 0 && o.highlight_grain < n)
    mark(s.x[o.highlight_grain], s.y[o.highlight_grain], s.radius[o.highlight_grain], 90);
  if (o.highlight_contact)
    for (const SnapshotContact& c : s.contacts)
      if (c.i == o.highlight_contact->first && c.j == o.highlight_contact->second)
        for (int q = 0; q <= 8; ++q)
          mark(c.xi + (c.xj - c.xi) * q / 8.0, c.yi + (c.yj - c.yi) * q / 8.0, 1.2 * hw1, 160);

  // --- overlay, in pixels: the cell's outline, the colour bar, the text
  const double k = L.font_scale;
  {
    // Around the cell and its walls (L.cell_*): the lines cross no grain centre.
    const auto a = v.to_pixel(L.cell_x0, L.cell_y0);
    const auto b = v.to_pixel(L.cell_x1, L.cell_y1);
    const double t = k;  // line thickness
    const std::uint8_t alpha = 150;
    paint.rect(a[0] - t / 2, a[1] - t / 2, b[0] + t / 2, a[1] + t / 2, st.outline, alpha);
    paint.rect(a[0] - t / 2, b[1] - t / 2, b[0] + t / 2, b[1] + t / 2, st.outline, alpha);
    paint.rect(a[0] - t / 2, a[1] + t / 2, a[0] + t / 2, b[1] - t / 2, st.outline, alpha);
    paint.rect(b[0] - t / 2, a[1] + t / 2, b[0] + t / 2, b[1] - t / 2, st.outline, alpha);
  }
  if (o.colour_bar && L.colour_bar.height() > 2) {
    const PixelRect& bar = L.colour_bar;
    const double line = font.line_height();
    // The part of the map the contacts use (Style::colormap_floor up).
    const int first = static_cast<int>(std::lround(floor * (Colormap::kEntries - 1)));
    const int entries = Colormap::kEntries - first;
    for (int i = 0; i < entries; ++i) {
      const double y0 = bar.y0 + bar.height() * i / entries;
      const double y1 = bar.y0 + bar.height() * (i + 1) / entries;
      paint.rect(bar.x0, y0, bar.x1, y1, cmap.entries()[first + i]);
    }
    // Ticks at nice values, and one at the scale itself (the top of the bar).
    const double step = tick_step(force_scale);
    std::vector<std::pair<double, std::string>> ticks;
    for (int i = 0; i * step <= force_scale * (1 + 1e-9); ++i) ticks.emplace_back(i * step, tick_label(i * step, step));
    const double px_per_force = bar.height() / force_scale;
    if (!ticks.empty() && (force_scale - ticks.back().first) * px_per_force < 1.1 * line) ticks.pop_back();
    char top_label[32];
    std::snprintf(top_label, sizeof top_label, "%.3g", force_scale);
    ticks.emplace_back(force_scale, top_label);
    for (const auto& [value, label] : ticks) {
      const double y = std::round(bar.y0 + value * px_per_force);
      // A notch across the bar, and the label clear of it (a dash beside a number reads as a minus).
      if (y - bar.y0 > 2 * k && bar.y1 - y > 2 * k)  // the ends need none
        paint.rect(bar.x0, y - std::floor(k / 2), bar.x1, y - std::floor(k / 2) + k, st.background, 200);
      paint.text(label, bar.x1 + 5 * k, y + std::round(0.5 * line), st.text);
    }
    std::string title = "|F|";
    if (o.force_scale.mode == ForceScale::Mode::Percentile) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " (p%g)", o.force_scale.value);
      title += buf;
    }
    paint.text(title, bar.x0, bar.y1 + 2.0 * line, st.text);
  }
  if (o.text && L.text_band.height() > 0) {
    const double line = font.line_height();
    const double top = L.text_band.y1;
    double top_line = top;
    for (const std::string& text_line : L.text_lines) {
      paint.text(text_line, L.text_band.x0, top_line, st.text);
      top_line -= std::round(line * 1.3);
    }
    if (o.color_by != ColorBy::None) {
      const double top2 = top_line;
      const double sw = std::round(0.8 * line);  // swatch
      auto swatch = [&](double x, Rgb8 c) {
        paint.rect(x, top2 - line + std::round(0.1 * line), x + sw, top2 - line + std::round(0.1 * line) + sw, c);
        return x + sw + 3 * k;
      };
      double x = L.text_band.x0;
      if (o.color_by == ColorBy::Contacts) {
        x = paint.text("grains by contact count:  ", x, top2, st.text);
        for (std::size_t i = 0; i < st.by_contacts.size(); ++i) {
          x = swatch(x, st.by_contacts[i]);
          x = paint.text(i + 1 < st.by_contacts.size() ? std::to_string(i) + "  " : std::to_string(i) + "+", x,
                     top2, st.text);
        }
      } else if (o.color_by == ColorBy::Rattlers) {
        if (s.rattler.empty()) {
          paint.text("grains by rattler status: not in this snapshot", x, top2, st.text);
        } else {
          x = paint.text("grains:  ", x, top2, st.text);
          x = swatch(x, st.rattler);
          x = paint.text("rattler (< 3 contacts, removed repeatedly)    ", x, top2, st.text);
          x = swatch(x, st.non_rattler);
          paint.text("backbone", x, top2, st.text);
        }
      } else {
        char buf[96];
        std::snprintf(buf, sizeof buf, "grains by |net contact force|, colour map 0 to %.3g (dimmed)",
                      static_cast<double>(max_force_sum));
        paint.text(buf, x, top2, st.text);
      }
    }
  }
  stats.quads = list.background.size() + list.overlay.size();
  stats.glyphs = list.glyphs.size();
  return list;
}

}  // namespace granular::render
