// A framebuffer object of a chosen size to draw pictures into, and its read-back
// as top-to-bottom RGB rows (what a PNG wants; GL's rows go bottom-up).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/gl_api.hpp"

namespace granular::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3, first row at the top
  const std::uint8_t* pixel(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

// A read-back as the GL keeps it: BGRA rows, the bottom one first (llvmpipe's own
// layout, so reading it is a copy), for a caller that converts off the GL thread.
struct BgraPicture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> bgra;  // width * height * 4
};
Image to_image(const BgraPicture& p);  // RGB, the top row first

// The largest picture this context can make: min(GL_MAX_RENDERBUFFER_SIZE,
// GL_MAX_VIEWPORT_DIMS) per side.
struct SizeLimits {
  int max_width = 0, max_height = 0;
};
SizeLimits size_limits(const GlApi& gl);
// Empty when width x height can be drawn here, else a message that names the limit.
std::string check_size(const GlApi& gl, int width, int height);

class OffscreenTarget {
 public:
  // Throws GraphicsError for a size of 0 or beyond the limits, or an incomplete FBO.
  OffscreenTarget(const GlApi& gl, int width, int height);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;

  void bind() const;  // draw into it (and set the viewport to all of it)
  // Copies it, pixel for pixel, into the default framebuffer with its bottom left
  // corner at (x, y), and leaves the default framebuffer bound.
  void blit_to_default(int x, int y) const;
  Image read() const;
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  const GlApi& gl_;
  int width_, height_;
  GLuint fbo_ = 0, colour_ = 0;
};

}  // namespace granular::render
