#include "render/font.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace granular::render {

namespace {

constexpr ImWchar kNu = 0x03BD;

// Distance from p to the segment a-b.
float segment_distance(float px, float py, float ax, float ay, float bx, float by) {
  const float dx = bx - ax, dy = by - ay;
  const float t = std::clamp(((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy), 0.0f, 1.0f);
  return std::hypot(px - (ax + t * dx), py - (ay + t * dy));
}

// A nu in the box w x h: a straight left stroke down to the foot, and a right
// stroke that rises from the foot with a bulge, anti-aliased.
void draw_nu(std::uint8_t* pixels, int pitch, int x, int y, int w, int h, float stroke) {
  const float pts[][2] = {{0.08f, 0.0f}, {0.42f, 1.0f}, {0.72f, 0.72f}, {0.90f, 0.38f}, {0.86f, 0.0f}};
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float px = i + 0.5f, py = j + 0.5f;
      float d = 1e9f;
      for (int s = 0; s + 1 < 5; ++s)
        d = std::min(d, segment_distance(px, py, pts[s][0] * (w - 1) + 0.5f, pts[s][1] * (h - 1) + 0.5f,
                                         pts[s + 1][0] * (w - 1) + 0.5f, pts[s + 1][1] * (h - 1) + 0.5f));
      const float c = std::clamp(0.5f * stroke + 0.5f - d, 0.0f, 1.0f);
      pixels[(y + j) * pitch + x + i] = static_cast<std::uint8_t>(std::lround(c * 255.0f));
    }
}

ImFont* add_default(ImFontAtlas& atlas, int scale) {
  ImFontConfig cfg;
  cfg.SizePixels = 13.0f * static_cast<float>(scale);
  cfg.OversampleH = cfg.OversampleV = 1;
  cfg.PixelSnapH = true;
  return atlas.AddFontDefault(&cfg);
}

}  // namespace

struct FontAtlas::Impl {
  ImFontAtlas atlas;
  ImFont* font = nullptr;
};

FontAtlas::FontAtlas(int scale) : scale_(std::max(1, scale)), impl_(new Impl) {
  // The nu takes the box of the 'v': learn it from a first build.
  ImFontGlyph v{};
  {
    ImFontAtlas probe;
    probe.Flags |= ImFontAtlasFlags_NoMouseCursors;
    ImFont* f = add_default(probe, scale_);
    probe.Build();
    v = *f->FindGlyph('v');
  }
  ImFontAtlas& atlas = impl_->atlas;
  atlas.Flags |= ImFontAtlasFlags_NoMouseCursors;
  impl_->font = add_default(atlas, scale_);
  const int nu_w = static_cast<int>(std::lround(v.X1 - v.X0));
  const int nu_h = static_cast<int>(std::lround(v.Y1 - v.Y0));
  const int nu_rect = atlas.AddCustomRectFontGlyph(impl_->font, kNu, nu_w, nu_h, v.AdvanceX, ImVec2(v.X0, v.Y0));
  unsigned char* pixels = nullptr;
  atlas.GetTexDataAsAlpha8(&pixels, &width_, &height_);
  const ImFontAtlasCustomRect* r = atlas.GetCustomRectByIndex(nu_rect);
  draw_nu(pixels, width_, r->X, r->Y, r->Width, r->Height, static_cast<float>(scale_));
  alpha_.assign(pixels, pixels + static_cast<std::size_t>(width_) * height_);
  line_height_ = impl_->font->FontSize;
}

FontAtlas::~FontAtlas() { delete impl_; }

Glyph FontAtlas::glyph(char32_t c) const {
  const ImFontGlyph* g = impl_->font->FindGlyph(c <= 0xFFFF ? static_cast<ImWchar>(c) : ImWchar('?'));
  if (!g) return {};
  return {g->X0, g->Y0, g->X1, g->Y1, g->U0, g->V0, g->U1, g->V1, g->AdvanceX, g->Visible != 0};
}

float FontAtlas::text_width(std::string_view utf8) const {
  float w = 0;
  for (char32_t c : decode_utf8(utf8)) w += glyph(c).advance;
  return w;
}

std::u32string decode_utf8(std::string_view s) {
  std::u32string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int extra = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + static_cast<std::size_t>(extra) >= s.size() + (extra == 0 ? 1 : 0)) {  // bad lead, or cut short
      out.push_back(0xFFFD);
      ++i;
      continue;
    }
    char32_t c = extra == 0 ? b : b & (0x3F >> extra);
    bool ok = true;
    for (int k = 1; k <= extra; ++k) {
      const auto cb = static_cast<unsigned char>(s[i + k]);
      if ((cb >> 6) != 2) ok = false;
      c = (c << 6) | (cb & 0x3F);
    }
    out.push_back(ok ? c : 0xFFFD);
    i += ok ? extra + 1 : 1;
  }
  return out;
}

}  // namespace granular::render
