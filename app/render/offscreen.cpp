#include "render/offscreen.hpp"

#include <algorithm>
#include <cstring>

#include "render/render_error.hpp"

namespace granular::render {

Image to_image(const BgraPicture& p) {
  Image img;
  img.width = p.width, img.height = p.height;
  img.rgb.resize(static_cast<std::size_t>(p.width) * p.height * 3);
  for (int y = 0; y < p.height; ++y) {
    const std::uint8_t* in = &p.bgra[static_cast<std::size_t>(p.height - 1 - y) * p.width * 4];
    std::uint8_t* out = &img.rgb[static_cast<std::size_t>(y) * p.width * 3];
    for (int x = 0; x < p.width; ++x, in += 4, out += 3) out[0] = in[2], out[1] = in[1], out[2] = in[0];
  }
  return img;
}

SizeLimits size_limits(const GlApi& gl) {
  GLint rb = 0, vp[2] = {0, 0};
  gl.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &rb);
  gl.GetIntegerv(GL_MAX_VIEWPORT_DIMS, vp);
  return {std::min(rb, vp[0]), std::min(rb, vp[1])};
}

std::string check_size(const GlApi& gl, int width, int height) {
  if (width <= 0 || height <= 0)
    return "the picture size " + std::to_string(width) + "x" + std::to_string(height) +
           " has a side of 0 or less; give WIDTHxHEIGHT with both at least 1, e.g. --size 1920x1080";
  const SizeLimits lim = size_limits(gl);
  if (width > lim.max_width || height > lim.max_height)
    return "the picture size " + std::to_string(width) + "x" + std::to_string(height) +
           " is beyond what this OpenGL can draw (" + gl.renderer + ": at most " + std::to_string(lim.max_width) +
           "x" + std::to_string(lim.max_height) +
           ", from GL_MAX_RENDERBUFFER_SIZE and GL_MAX_VIEWPORT_DIMS); choose a smaller --size";
  return {};
}

OffscreenTarget::OffscreenTarget(const GlApi& gl, int width, int height)
    : gl_(gl), width_(width), height_(height) {
  if (std::string why = check_size(gl, width, height); !why.empty()) throw SizeError(why);
  gl.GenRenderbuffers(1, &colour_);
  gl.BindRenderbuffer(GL_RENDERBUFFER, colour_);
  gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  gl.GenFramebuffers(1, &fbo_);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  const GLenum status = gl.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (gl.GetError() != GL_NO_ERROR || status != GL_FRAMEBUFFER_COMPLETE)
    throw GraphicsError("cannot make a " + std::to_string(width) + "x" + std::to_string(height) +
                        " framebuffer (out of memory?); choose a smaller --size");
}

OffscreenTarget::~OffscreenTarget() {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl_.DeleteFramebuffers(1, &fbo_);
  gl_.DeleteRenderbuffers(1, &colour_);
}

void OffscreenTarget::bind() const {
  gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_.Viewport(0, 0, width_, height_);
}

void OffscreenTarget::blit_to_default(int x, int y) const {
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  gl_.BlitFramebuffer(0, 0, width_, height_, x, y, x + width_, y + height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image OffscreenTarget::read() const {
  Image img;
  img.width = width_;
  img.height = height_;
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(width_) * height_ * 4);
  gl_.BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  check_gl(gl_, "glReadPixels");
  img.rgb.resize(static_cast<std::size_t>(width_) * height_ * 3);
  for (int y = 0; y < height_; ++y) {  // GL's first row is the bottom one
    const std::uint8_t* src = &rgba[static_cast<std::size_t>(height_ - 1 - y) * width_ * 4];
    std::uint8_t* dst = &img.rgb[static_cast<std::size_t>(y) * width_ * 3];
    for (int x = 0; x < width_; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return img;
}

}  // namespace granular::render
