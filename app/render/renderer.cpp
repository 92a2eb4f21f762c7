#include "render/renderer.hpp"

#include <map>
#include <string>
#include <vector>

#include "render/font.hpp"
#include "render/render_error.hpp"
#include "render/shader.hpp"

namespace granular::render {
namespace {

struct Program {
  GLuint id = 0;
  GLint to_ndc = -1, unit_per_px = -1, sampler = -1;
};

struct Batch {
  GLuint vao = 0, vbo = 0;
};

}  // namespace

struct Renderer::Impl {
  const GlApi& gl;
  Program disk, photo, segment, stroke, solid, glyph, image;
  Batch disks, photos, segments, quads;
  std::map<std::string, GLuint, std::less<>> colormap_textures;
  std::unique_ptr<FontAtlas> font;
  GLuint font_texture = 0;
  GLuint dense_texture = 0;

  explicit Impl(const GlApi& g) : gl(g) {}

  // The bound 2D texture is read texel for texel: no filtering, no wrapping.
  void nearest_clamped() {
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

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
    nearest_clamped();
    colormap_textures.emplace(map.name(), tex);
    return tex;
  }

  // The dense layer (dense_layer.hpp): premultiplied, so "over" is (1, 1 - alpha).
  void draw_dense(const DenseLayer& d, const std::array<float, 4>& pixel_to_ndc) {
    if (!dense_texture) gl.GenTextures(1, &dense_texture);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, dense_texture);
    gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);
    gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, d.width, d.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, d.rgba.data());
    nearest_clamped();
    gl.UseProgram(image.id);
    gl.Uniform4f(image.to_ndc, pixel_to_ndc[0], pixel_to_ndc[1], pixel_to_ndc[2], pixel_to_ndc[3]);
    gl.Uniform1i(image.sampler, 0);
    const std::vector<QuadInstance> quad{{static_cast<float>(d.x), static_cast<float>(d.y),
                                          static_cast<float>(d.x + d.width), static_cast<float>(d.y + d.height), 0.0f,
                                          0.0f, 1.0f, 1.0f, {255, 255, 255, 255}}};
    gl.BlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    draw_batch(quads, quad);
    gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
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
    nearest_clamped();
    return *font;
  }

};

Renderer::Renderer(const GlApi& gl) : impl_(std::make_unique<Impl>(gl)) {
  Impl& m = *impl_;
  m.disk = m.program("disk", "disk", nullptr);
  m.photo = m.program("photo", "photo", nullptr);
  m.segment = m.program("segment", "segment", "u_colormap");
  m.stroke = m.program("stroke", "segment", nullptr);
  m.solid = m.program("quad", "solid", nullptr);
  m.glyph = m.program("quad", "glyph", "u_atlas");
  m.image = m.program("quad", "image", "u_image");
  m.disks = m.batch(sizeof(DiskInstance), {{0, 3, GL_FLOAT, false, 0}, {1, 4, GL_UNSIGNED_BYTE, true, 12}});
  m.photos = m.batch(sizeof(PhotoInstance), {{0, 4, GL_FLOAT, false, 0},
                                             {1, 4, GL_FLOAT, false, 16},
                                             {2, 4, GL_FLOAT, false, 32},
                                             {3, 4, GL_FLOAT, false, 48},
                                             {4, 4, GL_FLOAT, false, 64}});
  m.segments = m.batch(sizeof(SegmentInstance), {{0, 4, GL_FLOAT, false, 0}, {1, 2, GL_FLOAT, false, 16}});
  m.quads = m.batch(sizeof(QuadInstance), {{0, 4, GL_FLOAT, false, 0},
                                           {1, 4, GL_FLOAT, false, 16},
                                           {2, 4, GL_UNSIGNED_BYTE, true, 32}});
  check_gl(gl, "creating the renderer");
}

Renderer::~Renderer() {
  Impl& m = *impl_;
  const GlApi& gl = m.gl;
  for (Batch* b : {&m.disks, &m.photos, &m.segments, &m.quads}) {
    gl.DeleteBuffers(1, &b->vbo);
    gl.DeleteVertexArrays(1, &b->vao);
  }
  for (Program* p : {&m.disk, &m.photo, &m.segment, &m.stroke, &m.solid, &m.glyph, &m.image}) gl.DeleteProgram(p->id);
  for (auto& [name, tex] : m.colormap_textures) gl.DeleteTextures(1, &tex);
  if (m.font_texture) gl.DeleteTextures(1, &m.font_texture);
  if (m.dense_texture) gl.DeleteTextures(1, &m.dense_texture);
}

void Renderer::draw(const Snapshot& s, const RenderOptions& o, int width, int height,
                    const std::optional<View>& view, int x, int y) {
  submit(build(s, o, width, height, view), x, y);
}

DrawList Renderer::build(const Snapshot& s, const RenderOptions& o, int width, int height,
                         const std::optional<View>& view) {
  return build_draw_list(s, o, style_, width, height, view, impl_->font_at(font_scale_for(width, height)));
}

const FontAtlas& Renderer::font(int scale) { return impl_->font_at(scale); }

void Renderer::submit(const DrawList& list, int x, int y) {
  Impl& m = *impl_;
  const GlApi& gl = m.gl;
  const int width = list.width, height = list.height;
  stats_ = list.stats;
  const Style& st = style_;
  gl.BindVertexArray(0);
  gl.Viewport(x, y, width, height);
  gl.Disable(GL_DEPTH_TEST);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_SCISSOR_TEST);  // the clear stays inside the region
  gl.Scissor(x, y, width, height);
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.ClearColor(st.background.r / 255.0f, st.background.g / 255.0f, st.background.b / 255.0f, 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  gl.Disable(GL_SCISSOR_TEST);
  const auto& w = list.world_to_ndc;
  const auto& p = list.pixel_to_ndc;
  const float unit_per_px = static_cast<float>(1.0 / list.view.scale);

  gl.UseProgram(m.solid.id);
  gl.Uniform4f(m.solid.to_ndc, p[0], p[1], p[2], p[3]);
  m.draw_batch(m.quads, list.background);

  gl.Enable(GL_SCISSOR_TEST);
  gl.Scissor(x + list.scissor.x, y + list.scissor.y, list.scissor.width, list.scissor.height);
  gl.UseProgram(m.disk.id);
  gl.Uniform4f(m.disk.to_ndc, w[0], w[1], w[2], w[3]);
  gl.Uniform1f(m.disk.unit_per_px, unit_per_px);
  m.draw_batch(m.disks, list.disks);
  if (!list.photo.empty()) {
    gl.UseProgram(m.photo.id);
    gl.Uniform4f(m.photo.to_ndc, w[0], w[1], w[2], w[3]);
    gl.Uniform1f(m.photo.unit_per_px, unit_per_px);
    m.draw_batch(m.photos, list.photo);
  }
  if (!list.dense.rgba.empty()) m.draw_dense(list.dense, p);
  gl.UseProgram(m.segment.id);
  gl.Uniform4f(m.segment.to_ndc, w[0], w[1], w[2], w[3]);
  gl.Uniform1f(m.segment.unit_per_px, unit_per_px);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, m.colormap_texture(colormap(list.colormap)));
  gl.Uniform1i(m.segment.sampler, 0);
  m.draw_batch(m.segments, list.segments);
  gl.UseProgram(m.disk.id);
  m.draw_batch(m.disks, list.marks);
  gl.Disable(GL_SCISSOR_TEST);

  gl.UseProgram(m.solid.id);
  gl.Uniform4f(m.solid.to_ndc, p[0], p[1], p[2], p[3]);
  m.draw_batch(m.quads, list.overlay);
  if (!list.strokes.empty()) {
    gl.UseProgram(m.stroke.id);
    gl.Uniform4f(m.stroke.to_ndc, p[0], p[1], p[2], p[3]);
    gl.Uniform1f(m.stroke.unit_per_px, 1.0f);
    m.draw_batch(m.quads, list.strokes);
  }
  if (!list.glyphs.empty()) {
    gl.UseProgram(m.glyph.id);
    gl.Uniform4f(m.glyph.to_ndc, p[0], p[1], p[2], p[3]);
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D, m.font_texture);
    gl.Uniform1i(m.glyph.sampler, 0);
    m.draw_batch(m.quads, list.glyphs);
  }
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  check_gl(gl, "drawing a snapshot");
}

}  // namespace granular::render
