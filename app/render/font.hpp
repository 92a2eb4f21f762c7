// Text for pictures: ImGui's font atlas used as a font library only (no ImGui
// context, no UI). The default font (ProggyClean) is rasterised at a whole
// multiple of its design size of 13 px, so its pixel-font outlines land on the
// pixel grid and stay crisp; its glyphs are ASCII and Latin-1, so the Greek nu
// is drawn into a custom atlas rectangle (ImFontAtlas::AddCustomRectFontGlyph).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace granular::render {

struct Glyph {
  float x0, y0, x1, y1;  // quad from the pen, pixels, y down from the line's top
  float u0, v0, u1, v1;  // atlas coordinates
  float advance;
  bool visible;
};

class FontAtlas {
 public:
  explicit FontAtlas(int scale);  // 13 * scale pixels
  ~FontAtlas();
  FontAtlas(const FontAtlas&) = delete;
  FontAtlas& operator=(const FontAtlas&) = delete;

  int scale() const { return scale_; }
  float line_height() const { return line_height_; }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& alpha() const { return alpha_; }  // width * height coverage
  // The glyph of a code point ('?' for one the font lacks).
  Glyph glyph(char32_t c) const;
  float text_width(std::string_view utf8) const;

 private:
  int scale_;
  float line_height_ = 0;
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> alpha_;
  struct Impl;
  Impl* impl_;
};

// Decodes UTF-8 (a bad byte becomes U+FFFD).
std::u32string decode_utf8(std::string_view text);

}  // namespace granular::render
