#include "render/dense_layer.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace granular::render {
namespace {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Premultiplied RGBA over the scissor rectangle, rows bottom up, in floats (an
// 8-bit canvas rounding at every "over", as an RGBA8 framebuffer does, measured
// 30 % slower for the same picture to within one level).
class Canvas {
 public:
  explicit Canvas(const ScissorRect& r) : r_(r), px_(static_cast<std::size_t>(r.width) * r.height * 4, 0.0f) {}

  // "over" at framebuffer pixel (i, j): colour c (0-1, straight) with alpha a.
  void over(int i, int j, float cr, float cg, float cb, float a) {
    i -= r_.x, j -= r_.y;
    if (i < 0 || j < 0 || i >= r_.width || j >= r_.height) return;
    float* p = &px_[(static_cast<std::size_t>(j) * r_.width + i) * 4];
    const float k = 1.0f - a;
    p[0] = cr * a + p[0] * k;
    p[1] = cg * a + p[1] * k;
    p[2] = cb * a + p[2] * k;
    p[3] = a + p[3] * k;
  }

  void write(std::vector<std::uint8_t>& out) const {
    out.resize(px_.size());
    for (std::size_t k = 0; k < px_.size(); ++k)
      out[k] = static_cast<std::uint8_t>(std::clamp(px_[k], 0.0f, 1.0f) * 255.0f + 0.5f);
  }

 private:
  ScissorRect r_;
  std::vector<float> px_;
};

// disk.frag at every pixel centre of the quad disk.vert would draw.
void disk(Canvas& c, const View& v, const DiskInstance& d) {
  const auto centre = v.to_pixel(d.x, d.y);
  const float r = static_cast<float>(d.r * v.scale);
  const float cx = static_cast<float>(centre[0]), cy = static_cast<float>(centre[1]);
  const float ext = r + 1.0f;
  const float rim = std::min(1.5f, 0.15f * r);
  const float cr = d.rgba[0] / 255.0f, cg = d.rgba[1] / 255.0f, cb = d.rgba[2] / 255.0f, ca = d.rgba[3] / 255.0f;
  const int i0 = static_cast<int>(std::floor(cx - ext)), i1 = static_cast<int>(std::ceil(cx + ext));
  const int j0 = static_cast<int>(std::floor(cy - ext)), j1 = static_cast<int>(std::ceil(cy + ext));
  const float reach2 = (r + 0.5f) * (r + 0.5f);  // beyond it the coverage is 0
  for (int j = j0; j < j1; ++j) {
    const float dy = j + 0.5f - cy;
    for (int i = i0; i < i1; ++i) {
      const float dx = i + 0.5f - cx;
      const float d2 = dx * dx + dy * dy;
      if (d2 >= reach2) continue;
      const float inside = r - std::sqrt(d2);
      const float coverage = smoothstep(-0.5f, 0.5f, inside);
      if (coverage <= 0.0f) continue;
      const float body = smoothstep(rim - 0.5f, rim + 0.5f, inside);
      const float shade = 0.55f + 0.45f * body;  // mix(c * 0.55, c, body)
      c.over(i, j, cr * shade, cg * shade, cb * shade, ca * coverage);
    }
  }
}

// A one-pixel line from end to end: one pixel per step of the major axis, at the
// line's height through that pixel's centre.
void line(Canvas& c, const View& v, const SegmentInstance& g, const Colormap& map) {
  const auto a = v.to_pixel(g.x0, g.y0), b = v.to_pixel(g.x1, g.y1);
  const Rgb8 col = map.at(g.t);
  const float cr = col.r / 255.0f, cg = col.g / 255.0f, cb = col.b / 255.0f;
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const bool x_major = std::abs(dx) >= std::abs(dy);
  const double u0 = x_major ? a[0] : a[1], u1 = x_major ? b[0] : b[1];
  const double w0 = x_major ? a[1] : a[0], dw = x_major ? dy : dx, du = x_major ? dx : dy;
  const double lo = std::min(u0, u1), hi = std::max(u0, u1);
  for (int k = static_cast<int>(std::floor(lo)); k <= static_cast<int>(std::floor(hi)); ++k) {
    const double u = std::clamp(k + 0.5, lo, hi);
    const double w = du != 0.0 ? w0 + (u - u0) * dw / du : w0;
    const int m = static_cast<int>(std::floor(w));
    if (x_major) c.over(k, m, cr, cg, cb, 1.0f);
    else c.over(m, k, cr, cg, cb, 1.0f);
  }
}

}  // namespace

void rasterise_dense_layer(DrawList& list) {
  if (list.disks.empty() && list.lines.empty()) return;
  Canvas canvas(list.scissor);
  for (const DiskInstance& d : list.disks) disk(canvas, list.view, d);
  const Colormap& map = colormap(list.colormap);
  for (const SegmentInstance& g : list.lines) line(canvas, list.view, g, map);
  list.dense.x = list.scissor.x, list.dense.y = list.scissor.y;
  list.dense.width = list.scissor.width, list.dense.height = list.scissor.height;
  canvas.write(list.dense.rgba);
  list.stats.dense_disks = list.disks.size();
  list.disks.clear();
  list.lines.clear();
}

}  // namespace granular::render
