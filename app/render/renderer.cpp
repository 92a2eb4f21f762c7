#include "render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "render/font.hpp"
#include "render/render_error.hpp"
#include "render/shader.hpp"

namespace granular::render {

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
  L.font_scale = std::max(1, static_cast<int>(std::min(std::lround(h / 540.0), std::lround(w / 960.0))));
  const double k = L.font_scale, line = 13.0 * k;
  const double margin = std::max(4.0, std::round(0.02 * std::min(w, h)));
  if (o.text) {
    // Wrap at the wide gaps between quantities (the font is monospaced).
    const auto max_chars = static_cast<std::size_t>(std::max(1.0, (w - 2 * margin) / (kGlyphAdvance * k)));
    std::vector<std::string> parts;
    if (!o.title.empty()) parts.push_back(o.title);
    const std::string line_text = status_line(s);
    for (std::size_t p = 0; p <= line_text.size();) {
      const std::size_t q = std::min(line_text.find("   ", p), line_text.size());
      parts.push_back(line_text.substr(p, q - p));
      p = q + 3;
    }
    for (const std::string& part : parts) {
      const std::size_t chars = decode_utf8(part).size();
      if (!L.text_lines.empty() && decode_utf8(L.text_lines.back()).size() + 3 + chars <= max_chars)
        L.text_lines.back() += "   " + part;
      else
        L.text_lines.push_back(part);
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

struct DiskInstance {
  float x, y, r;
  std::uint8_t rgba[4];
};
struct SegmentInstance {
  float x0, y0, x1, y1, t, half_width;
};
struct QuadInstance {
  float x0, y0, x1, y1, u0, v0, u1, v1;
  std::uint8_t rgba[4];
};
static_assert(sizeof(DiskInstance) == 16 && sizeof(SegmentInstance) == 24 && sizeof(QuadInstance) == 36);

struct Program {
  GLuint id = 0;
  GLint to_ndc = -1, unit_per_px = -1, sampler = -1;
};

struct Batch {
  GLuint vao = 0, vbo = 0;
};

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

struct Renderer::Impl {
  const GlApi& gl;
  Program disk, segment, solid, glyph;
  Batch disks, segments, quads;
  std::map<std::string, GLuint, std::less<>> colormap_textures;
  std::unique_ptr<FontAtlas> font;
  GLuint font_texture = 0;

  std::vector<DiskInstance> disk_data;
  std::vector<SegmentInstance> segment_data;
  std::vector<QuadInstance> quad_data, glyph_data;
  std::vector<std::uint32_t> order;

  explicit Impl(const GlApi& g) : gl(g) {}

  Program program(const char* vert, const char* frag, const char* sampler) {
    Program p;
    p.id = build_program(gl, vert, frag);
    p.to_ndc = gl.GetUniformLocation(p.id, "u_to_ndc");
    p.unit_per_px = gl.GetUniformLocation(p.id, "u_unit_per_px");
    if (sampler) p.sampler = gl.GetUniformLocation(p.id, sampler);
    return p;
  }

  // Attributes: {location, components, type, normalised, offset}.
  struct Attr {
    GLuint location;
    GLint size;
    GLenum type;
    bool normalised;
    std::size_t offset;
  };
  Batch batch(std::size_t stride, std::initializer_list<Attr> attrs) {
    Batch b;
    gl.GenVertexArrays(1, &b.vao);
    gl.GenBuffers(1, &b.vbo);
    gl.BindVertexArray(b.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, b.vbo);
    for (const Attr& a : attrs) {
      gl.EnableVertexAttribArray(a.location);
      gl.VertexAttribPointer(a.location, a.size, a.type, a.normalised ? GL_TRUE : GL_FALSE,
                             static_cast<GLsizei>(stride), reinterpret_cast<const void*>(a.offset));
      gl.VertexAttribDivisor(a.location, 1);
    }
    gl.BindVertexArray(0);
    return b;
  }

  template <class T>
  void draw_batch(const Batch& b, const std::vector<T>& data) {
    if (data.empty()) return;
    gl.BindVertexArray(b.vao);
    gl.BindBuffer(GL_ARRAY_BUFFER, b.vbo);
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(), GL_STREAM_DRAW);
    gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(data.size()));
  }

  GLuint colormap_texture(const Colormap& map) {
    if (auto it = colormap_textures.find(map.name()); it != colormap_textures.end()) return it->second;
    std::vector<std::uint8_t> rgba;
    for (const Rgb8& c : map.entries()) rgba.insert(rgba.end(), {c.r, c.g, c.b, 255});
    GLuint tex = 0;
    gl.GenTextures(1, &tex);
    gl.BindTexture(GL_TEXTURE_2D, tex);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, Colormap::kEntries, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    colormap_textures.emplace(map.name(), tex);
    return tex;
  }

  const FontAtlas& font_at(int scale) {
    if (font && font->scale() == scale) return *font;
    font = std::make_unique<FontAtlas>(scale);
    if (!font_texture) gl.GenTextures(1, &font_texture);
    gl.BindTexture(GL_TEXTURE_2D, font_texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, font->width(), font->height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                  font->alpha().data());
    // Glyphs are placed on whole pixels at the size they were rasterised at.
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    return *font;
  }

  static void put_rgba(std::uint8_t* out, Rgb8 c, std::uint8_t a = 255) {
    out[0] = c.r;
    out[1] = c.g;
    out[2] = c.b;
    out[3] = a;
  }
  void rect(double x0, double y0, double x1, double y1, Rgb8 c, std::uint8_t a = 255) {
    QuadInstance q{static_cast<float>(x0), static_cast<float>(y0), static_cast<float>(x1), static_cast<float>(y1),
                   0, 0, 0, 0, {}};
    put_rgba(q.rgba, c, a);
    quad_data.push_back(q);
  }
  // Text with its line's top at `top` (pixels, y up); returns the pen's end.
  double text(const FontAtlas& f, std::string_view utf8, double x, double top, Rgb8 c) {
    double pen = std::round(x);
    top = std::round(top);
    for (char32_t ch : decode_utf8(utf8)) {
      const Glyph g = f.glyph(ch);
      if (g.visible) {
        QuadInstance q{static_cast<float>(pen + g.x0), static_cast<float>(top - g.y1),
                       static_cast<float>(pen + g.x1), static_cast<float>(top - g.y0),
                       g.u0, g.v1, g.u1, g.v0, {}};
        put_rgba(q.rgba, c);
        glyph_data.push_back(q);
      }
      pen += g.advance;
    }
    return pen;
  }
};

Renderer::Renderer(const GlApi& gl) : impl_(std::make_unique<Impl>(gl)) {
  Impl& m = *impl_;
  m.disk = m.program("disk", "disk", nullptr);
  m.segment = m.program("segment", "segment", "u_colormap");
  m.solid = m.program("quad", "solid", nullptr);
  m.glyph = m.program("quad", "glyph", "u_atlas");
  m.disks = m.batch(sizeof(DiskInstance), {{0, 3, GL_FLOAT, false, 0}, {1, 4, GL_UNSIGNED_BYTE, true, 12}});
  m.segments = m.batch(sizeof(SegmentInstance), {{0, 4, GL_FLOAT, false, 0}, {1, 2, GL_FLOAT, false, 16}});
  m.quads = m.batch(sizeof(QuadInstance), {{0, 4, GL_FLOAT, false, 0},
                                           {1, 4, GL_FLOAT, false, 16},
                                           {2, 4, GL_UNSIGNED_BYTE, true, 32}});
  check_gl(gl, "creating the renderer");
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  const GlApi& gl = m.gl;
  for (Batch* b : {&m.disks, &m.segments, &m.quads}) {
    gl.DeleteBuffers(1, &b->vbo);
    gl.DeleteVertexArrays(1, &b->vao);
  }
  for (Program* p : {&m.disk, &m.segment, &m.solid, &m.glyph}) gl.DeleteProgram(p->id);
  for (auto& [name, tex] : m.colormap_textures) gl.DeleteTextures(1, &tex);
  if (m.font_texture) gl.DeleteTextures(1, &m.font_texture);
}

void Renderer::draw(const Snapshot& s, const RenderOptions& o, int width, int height,
                    const std::optional<View>& view_override) {
  Impl& m = *impl_;
  const GlApi& gl = m.gl;
  const Style& st = style_;
  stats_ = {};
  const Colormap& cmap = colormap(o.colormap);  // throws std::invalid_argument for a bad name
  const Layout L = fit(s, o, width, height);
  const View v = view_override ? *view_override : L.view;
  const double scale = v.scale, unit_per_px = 1.0 / v.scale;
  const double force_scale = o.force_scale.resolve(s);
  stats_.force_scale = force_scale;

  gl.BindVertexArray(0);
  gl.Viewport(0, 0, width, height);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_SCISSOR_TEST);
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.ClearColor(st.background.r / 255.0f, st.background.g / 255.0f, st.background.b / 255.0f, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);

  // world -> NDC, and the pixel -> NDC transform for the overlay.
  const float world_ndc[4] = {static_cast<float>(2.0 * scale / width), static_cast<float>(2.0 * scale / height),
                              static_cast<float>(-2.0 * v.origin_x * scale / width - 1.0),
                              static_cast<float>(-2.0 * v.origin_y * scale / height - 1.0)};
  const float pixel_ndc[4] = {2.0f / width, 2.0f / height, -1.0f, -1.0f};
  // What is on screen, in world units: everything else is culled.
  const double vis_x0 = v.origin_x, vis_x1 = v.origin_x + width * unit_per_px;
  const double vis_y0 = v.origin_y, vis_y1 = v.origin_y + height * unit_per_px;
  // The cell, whose periodic sides clip every image.
  const double px = s.width, py = s.periodic_y ? s.height : 0.0;
  const double clip_x0 = 0, clip_x1 = px;
  const double clip_y0 = s.periodic_y ? 0.0 : -1e30, clip_y1 = s.periodic_y ? py : 1e30;
  const double shifts_x[3] = {0.0, px, -px};
  const double shifts_y[3] = {0.0, py, -py};
  const int nsy = s.periodic_y ? 3 : 1;
  // Emits each image of a primitive with bounding box b whose box meets the cell
  // (periodic sides) and the view; returns how many.
  auto for_images = [&](double bx0, double by0, double bx1, double by1, auto&& emit) {
    for (int iy = 0; iy < nsy; ++iy)
      for (int ix = 0; ix < 3; ++ix) {
        const double sx = shifts_x[ix], sy = shifts_y[iy];
        if (bx1 + sx < clip_x0 || bx0 + sx > clip_x1 || by1 + sy < clip_y0 || by0 + sy > clip_y1) continue;
        if (bx1 + sx < vis_x0 || bx0 + sx > vis_x1 || by1 + sy < vis_y0 || by0 + sy > vis_y1) {
          ++stats_.culled;
          continue;
        }
        emit(sx, sy);
      }
  };

  // --- the cell's background
  m.quad_data.clear();
  m.glyph_data.clear();
  {
    const auto a = v.to_pixel(L.cell_x0, L.cell_y0), b = v.to_pixel(L.cell_x1, L.cell_y1);
    m.rect(a[0], a[1], b[0], b[1], st.cell);
  }
  gl.UseProgram(m.solid.id);
  gl.Uniform4f(m.solid.to_ndc, pixel_ndc[0], pixel_ndc[1], pixel_ndc[2], pixel_ndc[3]);
  m.draw_batch(m.quads, m.quad_data);
  stats_.quads += m.quad_data.size();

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
  m.disk_data.clear();
  m.disk_data.reserve(static_cast<std::size_t>(n) + n / 8);
  double mean_radius = 0;
  for (int i = 0; i < n; ++i) {
    const double x = s.x[i], y = s.y[i], r = s.radius[i];
    if (i < s.n_free) mean_radius += r;
    const Rgb8 c = grain_colour(i);
    for_images(x - r, y - r, x + r, y + r, [&](double sx, double sy) {
      DiskInstance d{static_cast<float>(x + sx), static_cast<float>(y + sy), static_cast<float>(r), {}};
      Impl::put_rgba(d.rgba, c);
      m.disk_data.push_back(d);
    });
  }
  mean_radius = s.n_free > 0 ? mean_radius / s.n_free : 0.5;

  // Scissor to the cell's periodic sides (pixels), within the framebuffer.
  {
    const auto a = v.to_pixel(clip_x0, s.periodic_y ? clip_y0 : vis_y0);
    const auto b = v.to_pixel(clip_x1, s.periodic_y ? clip_y1 : vis_y1);
    const int x0 = std::clamp(static_cast<int>(std::floor(a[0])), 0, width);
    const int x1 = std::clamp(static_cast<int>(std::ceil(b[0])), 0, width);
    const int y0 = std::clamp(static_cast<int>(std::floor(a[1])), 0, height);
    const int y1 = std::clamp(static_cast<int>(std::ceil(b[1])), 0, height);
    gl.Enable(GL_SCISSOR_TEST);
    gl.Scissor(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  }
  gl.UseProgram(m.disk.id);
  gl.Uniform4f(m.disk.to_ndc, world_ndc[0], world_ndc[1], world_ndc[2], world_ndc[3]);
  gl.Uniform1f(m.disk.unit_per_px, static_cast<float>(unit_per_px));
  m.draw_batch(m.disks, m.disk_data);
  stats_.disks = m.disk_data.size();

  // --- contacts, weakest first so that chains lie on top
  const std::size_t nc = s.contacts.size();
  m.order.resize(nc);
  std::iota(m.order.begin(), m.order.end(), 0u);
  std::sort(m.order.begin(), m.order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const float fa = std::abs(s.contacts[a].force), fb = std::abs(s.contacts[b].force);
    return fa < fb || (fa == fb && a < b);
  });
  m.segment_data.clear();
  m.segment_data.reserve(nc + nc / 8);
  const double hw0 = st.min_half_width * mean_radius, hw1 = st.max_half_width * mean_radius;
  for (std::uint32_t k : m.order) {
    const SnapshotContact& c = s.contacts[k];
    const double t = std::min(1.0, std::abs(c.force) / force_scale);
    const double hw = std::max(hw0 + (hw1 - hw0) * t, 0.5 * unit_per_px);
    const double bx0 = std::min(c.xi, c.xj) - hw, bx1 = std::max(c.xi, c.xj) + hw;
    const double by0 = std::min(c.yi, c.yj) - hw, by1 = std::max(c.yi, c.yj) + hw;
    for_images(bx0, by0, bx1, by1, [&](double sx, double sy) {
      m.segment_data.push_back({static_cast<float>(c.xi + sx), static_cast<float>(c.yi + sy),
                                static_cast<float>(c.xj + sx), static_cast<float>(c.yj + sy),
                                static_cast<float>(t), static_cast<float>(hw)});
    });
  }
  gl.UseProgram(m.segment.id);
  gl.Uniform4f(m.segment.to_ndc, world_ndc[0], world_ndc[1], world_ndc[2], world_ndc[3]);
  gl.Uniform1f(m.segment.unit_per_px, static_cast<float>(unit_per_px));
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, m.colormap_texture(cmap));
  gl.Uniform1i(m.segment.sampler, 0);
  m.draw_batch(m.segments, m.segment_data);
  stats_.contacts = m.segment_data.size();
  gl.Disable(GL_SCISSOR_TEST);

  // --- overlay, in pixels: the cell's outline, the colour bar, the text
  m.quad_data.clear();
  const double k = L.font_scale;
  {
    // Around the cell and its walls (L.cell_*): the lines cross no grain centre.
    const auto a = v.to_pixel(L.cell_x0, L.cell_y0);
    const auto b = v.to_pixel(L.cell_x1, L.cell_y1);
    const double t = k;  // line thickness
    const std::uint8_t alpha = 150;
    m.rect(a[0] - t / 2, a[1] - t / 2, b[0] + t / 2, a[1] + t / 2, st.outline, alpha);
    m.rect(a[0] - t / 2, b[1] - t / 2, b[0] + t / 2, b[1] + t / 2, st.outline, alpha);
    m.rect(a[0] - t / 2, a[1] + t / 2, a[0] + t / 2, b[1] - t / 2, st.outline, alpha);
    m.rect(b[0] - t / 2, a[1] + t / 2, b[0] + t / 2, b[1] - t / 2, st.outline, alpha);
  }
  const FontAtlas* font = (o.colour_bar || o.text) ? &m.font_at(L.font_scale) : nullptr;
  if (o.colour_bar && L.colour_bar.height() > 2) {
    const PixelRect& bar = L.colour_bar;
    const double line = font->line_height();
    for (int i = 0; i < Colormap::kEntries; ++i) {
      const double y0 = bar.y0 + bar.height() * i / Colormap::kEntries;
      const double y1 = bar.y0 + bar.height() * (i + 1) / Colormap::kEntries;
      m.rect(bar.x0, y0, bar.x1, y1, cmap.entries()[i]);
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
        m.rect(bar.x0, y - std::floor(k / 2), bar.x1, y - std::floor(k / 2) + k, st.background, 200);
      m.text(*font, label, bar.x1 + 5 * k, y + std::round(0.5 * line), st.text);
    }
    std::string title = "|F|";
    if (o.force_scale.mode == ForceScale::Mode::Percentile) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " (p%g)", o.force_scale.value);
      title += buf;
    }
    m.text(*font, title, bar.x0, bar.y1 + 2.0 * line, st.text);
  }
  if (o.text && L.text_band.height() > 0) {
    const double line = font->line_height();
    const double top = L.text_band.y1;
    double top_line = top;
    for (const std::string& text_line : L.text_lines) {
      m.text(*font, text_line, L.text_band.x0, top_line, st.text);
      top_line -= std::round(line * 1.3);
    }
    if (o.color_by != ColorBy::None) {
      const double top2 = top_line;
      const double sw = std::round(0.8 * line);  // swatch
      auto swatch = [&](double x, Rgb8 c) {
        m.rect(x, top2 - line + std::round(0.1 * line), x + sw, top2 - line + std::round(0.1 * line) + sw, c);
        return x + sw + 3 * k;
      };
      double x = L.text_band.x0;
      if (o.color_by == ColorBy::Contacts) {
        x = m.text(*font, "grains by contact count:  ", x, top2, st.text);
        for (std::size_t i = 0; i < st.by_contacts.size(); ++i) {
          x = swatch(x, st.by_contacts[i]);
          x = m.text(*font, i + 1 < st.by_contacts.size() ? std::to_string(i) + "  " : std::to_string(i) + "+", x,
                     top2, st.text);
        }
      } else if (o.color_by == ColorBy::Rattlers) {
        if (s.rattler.empty()) {
          m.text(*font, "grains by rattler status: not in this snapshot", x, top2, st.text);
        } else {
          x = m.text(*font, "grains:  ", x, top2, st.text);
          x = swatch(x, st.rattler);
          x = m.text(*font, "rattler (< 3 contacts, removed repeatedly)    ", x, top2, st.text);
          x = swatch(x, st.non_rattler);
          m.text(*font, "backbone", x, top2, st.text);
        }
      } else {
        char buf[96];
        std::snprintf(buf, sizeof buf, "grains by |net contact force|, colour map 0 to %.3g (dimmed)",
                      static_cast<double>(max_force_sum));
        m.text(*font, buf, x, top2, st.text);
      }
    }
  }
  gl.UseProgram(m.solid.id);
  gl.Uniform4f(m.solid.to_ndc, pixel_ndc[0], pixel_ndc[1], pixel_ndc[2], pixel_ndc[3]);
  m.draw_batch(m.quads, m.quad_data);
  stats_.quads += m.quad_data.size();
  if (!m.glyph_data.empty()) {
    gl.UseProgram(m.glyph.id);
    gl.Uniform4f(m.glyph.to_ndc, pixel_ndc[0], pixel_ndc[1], pixel_ndc[2], pixel_ndc[3]);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, m.font_texture);
    gl.Uniform1i(m.glyph.sampler, 0);
    m.draw_batch(m.quads, m.glyph_data);
  }
  stats_.glyphs = m.glyph_data.size();
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  check_gl(gl, "drawing a snapshot");
}

}  // namespace granular::render
