// What a picture of a snapshot is made of, as plain data: the draw list. Built on
// the CPU without OpenGL (tested alone: what is drawn where, periodic images,
// culling, colours, legends), then handed to the Renderer, which only submits it.
//
// Design note. Everything is an instanced quad shaped in the fragment shader:
// grains are disks from their signed distance, contacts are capsules, the colour
// bar and outlines are rectangles, text is glyph quads from ImGui's font atlas.
// The periodic images are made here (periodic.hpp: a grain or contact that
// crosses the seam is emitted again shifted by the period, and the cell is
// scissored, so each side shows its half), and instances off the view are culled.
// Contacts are sorted by force, so strong chains lie on top of weak ones. The
// one exception to quads: when grains are drawn kDenseGrainPixels across or less,
// the grains and the contacts at the one-pixel floor are drawn into an image on
// the CPU, the dense layer (dense_layer.hpp says why).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "granular/snapshot.hpp"
#include "render/colormap.hpp"
#include "render/font.hpp"

namespace granular::render {

// Photoelastic: free grains as photoelastic disks between crossed polarisers,
// fringes from the stress of their contact loads (shaders/photo.frag).
enum class ColorBy { None, Contacts, Rattlers, Force, Photoelastic };
const char* to_string(ColorBy);

// How contact forces map to colour and width: |F| / scale, clamped to [0, 1].
struct ForceScale {
  enum class Mode { Max, Percentile, Fixed } mode = Mode::Max;
  double value = 0.0;  // the percentile (0-100] or the fixed force
  // "auto" (the snapshot's max_force), "pNN" (NN-th percentile of |F|) or a force.
  // Throws std::invalid_argument.
  static ForceScale parse(const std::string& text);
  double resolve(const Snapshot& s) const;  // the scale for this snapshot (> 0)
};

struct RenderOptions {
  std::string colormap = "viridis";
  ForceScale force_scale;
  ColorBy color_by = ColorBy::None;
  bool colour_bar = true;
  bool text = true;
  bool dim_rattlers = false;  // the backbone overlay: rattlers drawn faint
  std::string title;          // shown before the text line (scene name)
  std::string note;           // a second line under the status (the rest certificate)
  // The picked grain, drawn marked (the GUI's hover): a particle index. (A
  // selected contact is the GUI's own overlay: a line, not a row of disks.)
  int highlight_grain = -1;
  // Small grains into the dense layer (kDenseGrainPixels); off: every grain and
  // contact an instance, as the tests' reference draws them.
  bool dense_layer = true;
};

// Colours of everything that is not the colour map (sRGB, 0-255).
struct Style {
  Rgb8 background{24, 24, 28};
  Rgb8 cell{34, 35, 41};
  Rgb8 free_grain{78, 80, 88};
  Rgb8 wall_grain{150, 110, 72};
  Rgb8 rattler{214, 86, 72};
  Rgb8 non_rattler{78, 80, 88};
  std::array<Rgb8, 7> by_contacts{{{60, 60, 66},     // 0
                                   {214, 86, 72},    // 1
                                   {230, 150, 60},   // 2
                                   {120, 150, 200},  // 3
                                   {86, 170, 110},   // 4
                                   {170, 120, 200},  // 5
                                   {225, 225, 230}}};  // 6 or more
  Rgb8 outline{200, 200, 210};
  Rgb8 text{230, 230, 235};
  Rgb8 highlight{255, 255, 255};
  // Contacts use the colour map from this fraction up, so the weakest stay visible
  // on the dark background in every map (magma starts at black).
  float colormap_floor = 0.15f;
  // Photoelastic fringe constant C: a grain squeezed across its diameter by the
  // force scale shows 8 C / pi fringe orders at its centre (0.3: about 3/4 of an
  // order, bright; grains under a third of it stay dim, as weak grains do in the
  // experiments).
  float photo_fringes = 0.3f;
  // Contact half-width at |F| = 0 and at the scale, in mean grain radii.
  float min_half_width = 0.03f;
  float max_half_width = 0.45f;
};

// world -> pixel: px = (world - origin) * scale, pixels from the bottom left.
struct View {
  double origin_x = 0, origin_y = 0;
  double scale = 1;  // pixels per world unit
  std::array<double, 2> to_pixel(double x, double y) const {
    return {(x - origin_x) * scale, (y - origin_y) * scale};
  }
};

struct PixelRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // bottom left, top right
  double width() const { return x1 - x0; }
  double height() const { return y1 - y0; }
};

// Where things go in a picture of width x height pixels.
struct Layout {
  int font_scale = 1;         // text is 13 * font_scale pixels
  PixelRect text_band;        // the text line(s), at the top
  std::vector<std::string> text_lines;  // the status line, wrapped to the picture's width
  PixelRect colour_bar;       // the bar itself (labels to its right): the contacts' |F|
  PixelRect grain_bar;        // the grains' |net force| bar, right of it (ColorBy::Force only; else empty)
  PixelRect cell_region;      // what the cell is fitted into
  View view;                  // fits the cell (walls included) into cell_region
  // The cell in world units: x in [0, width), y over the wall grains or the period.
  double cell_x0 = 0, cell_x1 = 0, cell_y0 = 0, cell_y1 = 0;
};
Layout make_layout(const Snapshot& s, const RenderOptions& options, int width, int height);

// Grains drawn this many pixels across (mean diameter) or less go to the dense layer.
inline constexpr double kDenseGrainPixels = 4.0;

struct FrameStats {
  std::size_t disks = 0, contacts = 0, quads = 0, glyphs = 0;  // instances drawn
  std::size_t dense_disks = 0, dense_lines = 0;                   // of those, in the dense layer
  std::size_t culled = 0;                                        // instances off the view
  double force_scale = 0;
};

// Instances as the shaders read them.
struct DiskInstance {
  float x, y, r;
  std::uint8_t rgba[4];
};
struct SegmentInstance {
  float x0, y0, x1, y1, t, half_width;  // t: position on the colour map, [0, 1]
};
struct QuadInstance {
  float x0, y0, x1, y1, u0, v0, u1, v1;
  std::uint8_t rgba[4];
};
// A photoelastic grain: its disk, the fringe constant C (fringe orders per unit of
// (sigma_1 - sigma_2) D, forces in units of the force scale), and its strongest
// kPhotoLoads normal contact loads, each the angle of the contact point from the
// centre and the force over the force scale (0: no load).
inline constexpr int kPhotoLoads = 8;
struct PhotoInstance {
  float x, y, r, fringes;
  float load[kPhotoLoads][2];
};
static_assert(sizeof(DiskInstance) == 16 && sizeof(SegmentInstance) == 24 && sizeof(QuadInstance) == 36 &&
              sizeof(PhotoInstance) == 80);

struct ScissorRect {
  int x = 0, y = 0, width = 0, height = 0;
};

// An image over the scissor rectangle at (x, y), premultiplied RGBA8, rows bottom
// up (GL's order); empty when the list draws its grains as instances.
struct DenseLayer {
  int x = 0, y = 0, width = 0, height = 0;
  std::vector<std::uint8_t> rgba;
};

// In drawing order: the cell's background (pixels), grains and contacts (world
// units, scissored to the cell), then the overlay and the text (pixels).
struct DrawList {
  int width = 0, height = 0;
  View view;
  Layout layout;
  std::array<float, 4> world_to_ndc{}, pixel_to_ndc{};  // x scale, y scale, x offset, y offset
  std::vector<QuadInstance> background;
  std::vector<DiskInstance> disks;
  std::vector<PhotoInstance> photo;  // ColorBy::Photoelastic: the free grains, drawn after `disks`
  std::vector<SegmentInstance> segments;
  std::vector<SegmentInstance> lines;  // contacts at the one-pixel floor of small grains (to the dense layer)
  DenseLayer dense;                    // disks and lines rasterised on the CPU, drawn before `segments`
  std::vector<DiskInstance> marks;  // highlights, over the contacts
  ScissorRect scissor;
  std::vector<QuadInstance> overlay, glyphs;
  // Lines in pixels, over the overlay (the plots, plot.hpp): a capsule from
  // (x0, y0) to (x1, y1), half-width u0 pixels, of colour rgba.
  std::vector<QuadInstance> strokes;
  std::string colormap;
  int font_scale = 1;
  FrameStats stats;
};

// The font is the one the glyphs will be drawn with (its scale must be the
// layout's: font_scale_for(width, height)).
DrawList build_draw_list(const Snapshot& s, const RenderOptions& options, const Style& style, int width, int height,
                         const std::optional<View>& view, const FontAtlas& font);
int font_scale_for(int width, int height);

// The text line: "ν = 0.840   Z = 3.98   Z (rattler-free) = 4.10   p = 1.2e-03   step 12345".
std::string status_line(const Snapshot& s);

}  // namespace granular::render
