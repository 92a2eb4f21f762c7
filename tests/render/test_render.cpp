// The renderer through OSMesa, no display: pixels at known places of hand-made
// snapshots, reference pictures, repeatability, and the GL-side checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "granular/error.hpp"
#include "render/colormap.hpp"
#include "render/font.hpp"
#include "render/gl_api.hpp"
#include "render/headless.hpp"
#include "render/png_io.hpp"
#include "render/render_error.hpp"
#include "render_test_util.hpp"
#include "synthetic_packing.hpp"

namespace granular::render::testing {
namespace {

namespace fs = std::filesystem;

// Ten wide, walls at y = 0 and 8; six free grains:
//   0 A (3.0, 4.0) and 1 B (4.1, 4.0), touching, |F| = 0.6
//   2 C (9.5, 2.0) and 3 D (0.4, 2.0), touching across the seam, |F| = 0.2
//   4 E (0.2, 6.0), straddling the seam, no contacts
//   5 F (6.5, 5.5), alone (a rattler)
Snapshot hand_made() {
  Snapshot s;
  s.width = 10;
  s.height = 8;
  s.y_bottom = 0;
  s.y_top = 8;
  s.wall_radius = 0.5f;
  const float fx[] = {3.0f, 4.1f, 9.5f, 0.4f, 0.2f, 6.5f};
  const float fy[] = {4.0f, 4.0f, 2.0f, 2.0f, 6.0f, 5.5f};
  const float fr[] = {0.6f, 0.6f, 0.6f, 0.6f, 0.5f, 0.5f};
  for (int i = 0; i < 6; ++i) {
    s.x.push_back(fx[i]);
    s.y.push_back(fy[i]);
    s.radius.push_back(fr[i]);
    s.kind.push_back(GrainKind::Free);
  }
  s.n_free = 6;
  for (int side = 0; side < 2; ++side)
    for (int c = 0; c < 10; ++c) {
      s.x.push_back(c + 0.5f);
      s.y.push_back(side == 0 ? 0.0f : 8.0f);
      s.radius.push_back(0.5f);
      s.kind.push_back(side == 0 ? GrainKind::Bottom : GrainKind::Top);
    }
  const int n = static_cast<int>(s.x.size());
  s.contact_count.assign(n, 0);
  s.contact_count[0] = s.contact_count[1] = s.contact_count[2] = s.contact_count[3] = 1;
  s.force_sum.assign(n, 0.0f);
  s.force_sum[0] = 0.6f;
  s.force_sum[1] = 0.3f;
  s.rattler = {0, 0, 1, 1, 1, 1};
  SnapshotContact ab{0, 1, 0.6f, 3.0f, 4.0f, 4.1f, 4.0f};
  SnapshotContact cd{2, 3, 0.2f, 9.5f, 2.0f, 10.4f, 2.0f};  // j's image end point, beyond the seam
  s.contacts = {ab, cd};
  s.max_force = 0.6f;
  s.nu = 0.8412;
  s.z = 0.67;
  s.z_rattler_free = 4.0;
  s.pressure = 0.0123;
  s.step = 4321;
  return s;
}

constexpr int kW = 480, kH = 320;

struct Picture {
  Image img;
  Layout layout;
  std::array<int, 3> at_world(double x, double y) const {
    const auto p = layout.view.to_pixel(x, y);
    return at(img, p[0], p[1]);
  }
};

Picture draw(Headless& h, const Snapshot& s, const RenderOptions& o) {
  return {h.render(s, o), make_layout(s, o, h.width(), h.height())};
}

RenderOptions fixed_scale(double f) {
  RenderOptions o;
  o.force_scale.mode = ForceScale::Mode::Fixed;
  o.force_scale.value = f;
  return o;
}

TEST(RenderPixels, GrainCentreHasTheGrainsColour) {
  Headless h(kW, kH);
  const Style st;
  const Picture p = draw(h, hand_made(), RenderOptions{});
  EXPECT_TRUE(close(p.at_world(6.5, 5.5), rgb(st.free_grain), 1)) << "free grain F";
  EXPECT_TRUE(close(p.at_world(0.2, 6.0), rgb(st.free_grain), 1)) << "free grain E";
  EXPECT_TRUE(close(p.at_world(7.5, 0.0), rgb(st.wall_grain), 1)) << "bottom wall grain";
  EXPECT_TRUE(close(p.at_world(2.5, 8.0), rgb(st.wall_grain), 1)) << "top wall grain";
  EXPECT_NE(rgb(st.wall_grain), rgb(st.free_grain));
}

// The colour-map entry a contact of |F| / scale = t gets: the map from
// Style::colormap_floor up (so the weakest never vanish into the background),
// as the draw list and the shader compute it, in float.
int entry_for(double t) {
  const double floor = Style{}.colormap_floor;
  const float tf = static_cast<float>(floor + (1.0 - floor) * t);
  return static_cast<int>(std::clamp(tf, 0.0f, 1.0f) * 255.0f + 0.5f);
}

TEST(RenderPixels, ContactMidpointHasTheColourMapsColour) {
  Headless h(kW, kH);
  const Snapshot s = hand_made();
  // |F| / scale = 0.6
  Picture p = draw(h, s, fixed_scale(1.0));
  EXPECT_TRUE(close(p.at_world(3.55, 4.0), csv_colour("viridis", entry_for(0.6)), 1));
  // auto: the scale is the snapshot's largest force, 0.6 -> the top entry
  p = draw(h, s, RenderOptions{});
  EXPECT_TRUE(close(p.at_world(3.55, 4.0), csv_colour("viridis", 255), 1));
  RenderOptions o = fixed_scale(2.0);  // 0.3
  o.colormap = "magma";
  p = draw(h, s, o);
  EXPECT_TRUE(close(p.at_world(3.55, 4.0), csv_colour("magma", entry_for(0.3)), 1));
  o.colormap = "cividis";
  o.force_scale.value = 0.75;  // 0.8
  p = draw(h, s, o);
  EXPECT_TRUE(close(p.at_world(3.55, 4.0), csv_colour("cividis", entry_for(0.8)), 1));
}

// In magma the weakest contact is no longer black on the dark background: the
// map starts at its floor, well clear of the cell's colour.
TEST(RenderPixels, WeakestContactsStandOutInEveryMap) {
  const Style st;
  for (const std::string& name : render::colormap_names()) {
    const auto c = csv_colour(name, entry_for(0.0));
    const int d = std::abs(c[0] - st.cell.r) + std::abs(c[1] - st.cell.g) + std::abs(c[2] - st.cell.b);
    EXPECT_GT(d, 60) << name << ": the weakest contact's colour is too close to the cell's";
  }
}

TEST(RenderPixels, EmptySpaceHasTheBackgroundColour) {
  Headless h(kW, kH);
  const Style st;
  const Picture p = draw(h, hand_made(), RenderOptions{});
  EXPECT_TRUE(close(p.at_world(8.0, 6.5), rgb(st.cell), 0)) << "inside the cell, no grain";
  EXPECT_TRUE(close(p.at_world(2.0, 2.5), rgb(st.cell), 0)) << "inside the cell, no grain";
  EXPECT_TRUE(close(at(p.img, 2, 2), rgb(st.background), 0)) << "the picture's corner, outside the cell";
  EXPECT_TRUE(close(p.at_world(-0.6, 4.0), rgb(st.background), 0)) << "left of the cell";
}

TEST(RenderPixels, ContactAcrossTheSeamShowsOnBothSides) {
  Headless h(kW, kH);
  const Picture p = draw(h, hand_made(), fixed_scale(1.0));
  const auto want = csv_colour("viridis", entry_for(0.2));
  EXPECT_TRUE(close(p.at_world(9.8, 2.0), want, 1)) << "right of the seam (i's side)";
  EXPECT_TRUE(close(p.at_world(0.2, 2.0), want, 1)) << "left of the seam (the image)";
  EXPECT_TRUE(close(p.at_world(0.2, 2.4), rgb(Style{}.free_grain), 1)) << "grain D beside the line";
}

TEST(RenderPixels, GrainStraddlingTheSeamShowsOnBothSides) {
  Headless h(kW, kH);
  const Style st;
  const Picture p = draw(h, hand_made(), RenderOptions{});
  EXPECT_TRUE(close(p.at_world(0.05, 6.0), rgb(st.free_grain), 1)) << "E itself";
  EXPECT_TRUE(close(p.at_world(9.9, 6.0), rgb(st.free_grain), 1)) << "E's image right of the seam";
  EXPECT_TRUE(close(p.at_world(9.55, 6.0), rgb(st.cell), 0)) << "beyond the image";
  EXPECT_TRUE(close(p.at_world(10.1, 6.0), rgb(st.background), 0)) << "outside the cell: clipped";
}

TEST(RenderPixels, PeriodicBoxWrapsInBothDirections) {
  Snapshot s;
  s.periodic_y = true;
  s.width = 8;
  s.height = 6;
  s.y_bottom = 0;
  s.y_top = 6;
  s.x = {4.0f, 4.0f, 7.8f};
  s.y = {5.7f, 0.4f, 3.0f};
  s.radius = {0.5f, 0.5f, 0.5f};
  s.kind.assign(3, GrainKind::Free);
  s.n_free = 3;
  s.contact_count = {1, 1, 0};
  s.force_sum.assign(3, 0.0f);
  s.contacts = {SnapshotContact{0, 1, 0.5f, 4.0f, 5.7f, 4.0f, 6.4f}};
  s.max_force = 0.5f;
  Headless h(400, 400);
  const Picture p = draw(h, s, fixed_scale(1.0));
  const auto want = csv_colour("viridis", entry_for(0.5));
  EXPECT_TRUE(close(p.at_world(4.0, 5.95), want, 1)) << "below the top seam";
  EXPECT_TRUE(close(p.at_world(4.0, 0.1), want, 1)) << "above the bottom seam (image)";
  EXPECT_TRUE(close(p.at_world(0.1, 3.0), rgb(Style{}.free_grain), 1)) << "grain 2's image at the left";
}

TEST(RenderPixels, ColourByRattlersContactsAndForce) {
  Headless h(kW, kH);
  const Style st;
  const Snapshot s = hand_made();
  RenderOptions o;
  o.color_by = ColorBy::Rattlers;
  Picture p = draw(h, s, o);
  EXPECT_TRUE(close(p.at_world(6.5, 5.5), rgb(st.rattler), 1));
  EXPECT_TRUE(close(p.at_world(2.8, 4.4), rgb(st.non_rattler), 1));
  EXPECT_TRUE(close(p.at_world(7.5, 0.0), rgb(st.wall_grain), 1)) << "walls keep their colour";
  o.color_by = ColorBy::Contacts;
  p = draw(h, s, o);
  EXPECT_TRUE(close(p.at_world(6.5, 5.5), rgb(st.by_contacts[0]), 1));
  EXPECT_TRUE(close(p.at_world(2.8, 4.4), rgb(st.by_contacts[1]), 1));
  o.color_by = ColorBy::Force;  // |net force| / largest: A 1.0, B 0.5, dimmed to 3/4
  p = draw(h, s, o);
  const auto top = csv_colour("viridis", 255);
  EXPECT_TRUE(close(p.at_world(2.8, 4.4), {top[0] * 3 / 4, top[1] * 3 / 4, top[2] * 3 / 4}, 1));
}

// Photoelastic grains against the closed form: a disk of diameter D squeezed
// across a diameter by F shows, on that diameter at distance t from the centre,
// sigma_1 - sigma_2 = (2 F / pi) (2 / (D - 2t) + 2 / (D + 2t)) (Frocht's
// diametral compression), so the light there is sin^2(pi C (sigma_1 - sigma_2) D).
// An unloaded grain is dark, wall particles keep their colour.
TEST(RenderPixels, PhotoelasticDiskUnderDiametralLoadMatchesTheClosedForm) {
  Snapshot s;
  s.width = 10;
  s.height = 8;
  s.y_bottom = 0;
  s.y_top = 8;
  s.wall_radius = 0.5f;
  // 0 the disk, radius 2 at (5, 4); 1 and 2 press on it from below and above;
  // 3 alone (no load).
  const float xs[] = {5.0f, 5.0f, 5.0f, 8.5f}, ys[] = {4.0f, 1.25f, 6.75f, 4.0f}, rs[] = {2.0f, 0.75f, 0.75f, 0.8f};
  for (int i = 0; i < 4; ++i) {
    s.x.push_back(xs[i]);
    s.y.push_back(ys[i]);
    s.radius.push_back(rs[i]);
    s.kind.push_back(GrainKind::Free);
  }
  s.n_free = 4;
  for (int c = 0; c < 10; ++c) {
    s.x.push_back(c + 0.5f);
    s.y.push_back(0.0f);
    s.radius.push_back(0.5f);
    s.kind.push_back(GrainKind::Bottom);
  }
  s.contact_count.assign(s.x.size(), 0);
  s.force_sum.assign(s.x.size(), 0.0f);
  const float F = 0.25f;
  s.contacts = {SnapshotContact{0, 1, F, 5.0f, 4.0f, 5.0f, 1.25f}, SnapshotContact{0, 2, F, 5.0f, 4.0f, 5.0f, 6.75f}};
  s.max_force = F;
  RenderOptions o = fixed_scale(F);
  o.color_by = ColorBy::Photoelastic;
  o.text = false;
  Headless h(800, 640);
  const Picture p = draw(h, s, o);
  const Style st;
  const double C = st.photo_fringes, D = 4.0, pi = std::acos(-1.0);
  const float light_r = 1.0f;  // the light's red channel (photo.frag)
  for (double t : {-1.2, -0.8, -0.4, 0.0, 0.4, 0.8, 1.2}) {
    const double dsig = (2.0 / pi) * (2.0 / (D - 2 * t) + 2.0 / (D + 2 * t));  // in F per unit length, F = 1
    const double expected = std::pow(std::sin(pi * C * dsig * D), 2.0) * light_r * 255.0;
    const auto px = p.at_world(5.0, 4.0 + t);
    EXPECT_NEAR(px[0], expected, 6.0) << "on the loaded diameter at t = " << t << " (fringe order " << C * dsig * D
                                      << ")";
  }
  // Off the loaded diameter the light differs from the diameter's at the same
  // distance (the pattern is not radial).
  EXPECT_GT(std::abs(p.at_world(5.0, 4.0 + 1.2)[0] - p.at_world(5.0 + 1.2, 4.0)[0]), 20);
  EXPECT_TRUE(close(p.at_world(8.5, 4.0), {0, 0, 0}, 2)) << "an unloaded grain is dark";
  EXPECT_TRUE(close(p.at_world(7.5, 0.0), rgb(st.wall_grain), 1)) << "wall particles keep their colour";
}

TEST(RenderPixels, TextLineAndColourBarAreDrawn) {
  Headless h(kW, kH);
  const Style st;
  RenderOptions o = fixed_scale(1.0);
  const Picture p = draw(h, hand_made(), o);
  int text_pixels = 0;
  for (int y = static_cast<int>(p.layout.text_band.y0); y < static_cast<int>(p.layout.text_band.y1); ++y)
    for (int x = 0; x < kW; ++x) text_pixels += close(at(p.img, x, y), rgb(st.text), 8) ? 1 : 0;
  EXPECT_GT(text_pixels, 100) << "the text line";
  const PixelRect& bar = p.layout.colour_bar;
  ASSERT_GT(bar.height(), 50);
  const double xm = 0.5 * (bar.x0 + bar.x1);
  EXPECT_TRUE(close(at(p.img, xm, bar.y0 + 0.5), csv_colour("viridis", static_cast<int>(std::lround(Style{}.colormap_floor * 255))), 1))
      << "bottom of the bar: the map's floor, where contacts start";
  EXPECT_TRUE(close(at(p.img, xm, bar.y1 - 0.5), csv_colour("viridis", 255), 1)) << "top of the bar";
  EXPECT_NE(status_line(hand_made()).find("\xCE\xBD = 0.841"), std::string::npos);
  EXPECT_NE(status_line(hand_made()).find("step 4321"), std::string::npos);
  EXPECT_NE(status_line(hand_made()).find("p = 0.0123"), std::string::npos);
}

// Every colouring has its legend (#30 item 10): grains coloured by their net
// force get their own bar, right of the contacts', from the map's foot to its
// top dimmed as the grains are; the contacts' bar keeps its floor. Other
// colourings have the one bar.
TEST(RenderPixels, NetForceColouringHasItsOwnColourBar) {
  Headless h(kW, kH);
  RenderOptions o = fixed_scale(1.0);
  o.color_by = ColorBy::Force;
  const Picture p = draw(h, hand_made(), o);
  const PixelRect& contacts = p.layout.colour_bar;
  const PixelRect& grains = p.layout.grain_bar;
  ASSERT_GT(grains.height(), 50);
  EXPECT_GT(grains.x0, contacts.x1 + 20) << "the two bars and their labels side by side";
  EXPECT_EQ(grains.y0, contacts.y0);
  const double xm = 0.5 * (grains.x0 + grains.x1);
  auto dim = [](std::array<int, 3> c) { return std::array<int, 3>{c[0] * 3 / 4, c[1] * 3 / 4, c[2] * 3 / 4}; };
  EXPECT_TRUE(close(at(p.img, xm, grains.y0 + 0.5), dim(csv_colour("viridis", 0)), 1)) << "the foot: no net force";
  EXPECT_TRUE(close(at(p.img, xm, grains.y1 - 0.5), dim(csv_colour("viridis", 255)), 1)) << "the top: the largest";
  EXPECT_TRUE(close(at(p.img, 0.5 * (contacts.x0 + contacts.x1), contacts.y1 - 0.5), csv_colour("viridis", 255), 1))
      << "the contacts' bar as before";
  EXPECT_LT(grains.x1 + 9 * 7, kW) << "the grain bar's labels inside the picture";
  o.color_by = ColorBy::Contacts;
  EXPECT_EQ(draw(h, hand_made(), o).layout.grain_bar.height(), 0);
}

TEST(RenderPixels, InstancesOffTheViewAreCulled) {
  Headless h(kW, kH);
  const Snapshot s = synthetic_packing(2000, false, 7);
  h.render(s, RenderOptions{});
  const FrameStats all = h.renderer().last_frame();
  EXPECT_GE(all.disks, s.x.size());
  EXPECT_GE(all.contacts, s.contacts.size());
  View zoom;  // a corner: 8 world units across the picture
  zoom.scale = kW / 8.0;
  zoom.origin_x = 1.0;
  zoom.origin_y = 1.0;
  h.renderer().draw(s, RenderOptions{}, kW, kH, zoom);
  const FrameStats part = h.renderer().last_frame();
  EXPECT_LT(part.disks, all.disks / 10);
  EXPECT_LT(part.contacts, all.contacts / 10);
  EXPECT_GT(part.culled, all.disks / 2);
}

// The dense layer (dense_layer.hpp) against the instanced drawing it replaces,
// the brute-force reference: grains 2-3 pixels across, drawn both ways.
namespace dense {

// Per channel: the mean and the largest difference, and how many pixels differ by
// more than `tolerance` levels in any channel.
struct Difference {
  double mean = 0;
  int max = 0;
  std::size_t over = 0;
};
Difference compare(const Image& a, const Image& b, int tolerance) {
  Difference d;
  for (std::size_t k = 0; k < a.rgb.size(); ++k) {
    const int e = std::abs(static_cast<int>(a.rgb[k]) - static_cast<int>(b.rgb[k]));
    d.mean += e, d.max = std::max(d.max, e);
  }
  for (std::size_t p = 0; p < a.rgb.size(); p += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(static_cast<int>(a.rgb[p + c]) - static_cast<int>(b.rgb[p + c])) > tolerance) {
        ++d.over;
        break;
      }
  d.mean /= static_cast<double>(a.rgb.size());
  return d;
}

}  // namespace dense

TEST(RenderPixels, DenseLayerDrawsSmallGrainsAsTheInstancesDo) {
  Headless h(640, 400);
  Snapshot s = synthetic_packing(20000, false, 11);
  s.contacts.clear();  // grains alone: the same arithmetic, so (nearly) the same pixels
  RenderOptions on, off;
  on.text = off.text = false;
  off.dense_layer = false;
  const Image fast = h.render(s, on);
  ASSERT_GT(h.renderer().last_frame().dense_disks, s.x.size() / 2) << "grains this small go to the dense layer";
  const Image reference = h.render(s, off);
  EXPECT_EQ(h.renderer().last_frame().dense_disks, 0u);
  const dense::Difference d = dense::compare(fast, reference, 2);
  EXPECT_LT(d.mean, 0.3) << d.over << " pixels more than 2 levels apart; largest " << d.max;
  EXPECT_LT(d.over, fast.rgb.size() / 3 / 1000) << "pixels more than 2 levels apart; largest " << d.max;
}

TEST(RenderPixels, DenseLayerContactsAreOnePixelLinesInTheColourMapsColour) {
  Headless h(640, 400);
  const Snapshot s = synthetic_packing(20000, false, 11);
  RenderOptions on, off;
  on.text = off.text = false;
  off.dense_layer = false;
  const Image fast = h.render(s, on);
  const FrameStats st = h.renderer().last_frame();
  ASSERT_GT(st.dense_lines, s.contacts.size() / 2);
  EXPECT_LT(st.dense_lines, st.contacts) << "the strongest contacts stay capsules, over the lines";
  const Image reference = h.render(s, off);
  // A line and a one-pixel anti-aliased capsule cover the same path with
  // different edges: the pictures agree on average, not pixel for pixel.
  const dense::Difference d = dense::compare(fast, reference, 40);
  EXPECT_LT(d.mean, 5.5) << d.over << " pixels more than 40 levels apart";
  EXPECT_LT(d.over, fast.rgb.size() / 3 / 20) << "mean difference " << d.mean;
  // Zoomed in, grains are large again and nothing goes to the dense layer.
  View zoom;
  zoom.scale = 40.0;
  h.renderer().draw(s, on, 640, 400, zoom);
  EXPECT_EQ(h.renderer().last_frame().dense_disks, 0u);
  EXPECT_EQ(h.renderer().last_frame().dense_lines, 0u);
}

TEST(RenderRepeat, TheSameSnapshotGivesTheSamePicture) {
  const Snapshot s = synthetic_packing(600, false, 3);
  RenderOptions o;
  o.color_by = ColorBy::Contacts;
  Image a, b, c;
  {
    Headless h(640, 360);
    a = h.render(s, o);
    b = h.render(s, o);
  }
  {
    Headless h(640, 360);
    c = h.render(s, o);
  }
  EXPECT_TRUE(a.rgb == b.rgb) << "two frames, one renderer";
  EXPECT_TRUE(a.rgb == c.rgb) << "two renderers";
}

// --- reference pictures --------------------------------------------------------
//
// tests/render/reference/NAME.png, made by this program: run
//   GRANULAR_UPDATE_REFERENCES=1 ctest -R RenderReference
// and look at each picture before committing it.

constexpr int kChannelTolerance = 16;       // per channel, 0-255
constexpr double kBadFractionAllowed = 2e-4;  // pixels beyond it (edge rounding of another llvmpipe)

void expect_matches_reference(const Image& img, const std::string& name) {
  const fs::path out = output_dir() / (name + ".png");
  write_png(out.string(), img);
  const fs::path ref = fs::path(GRANULAR_RENDER_REFERENCE_DIR) / (name + ".png");
  if (const char* u = std::getenv("GRANULAR_UPDATE_REFERENCES"); u && std::strcmp(u, "0") != 0) {
    write_png(ref.string(), img);
    std::printf("wrote reference %s: look at it before committing\n", ref.c_str());
    return;
  }
  ASSERT_TRUE(fs::exists(ref)) << "no reference " << ref << "; make it with GRANULAR_UPDATE_REFERENCES=1 ctest -R "
                               << "RenderReference and look at it";
  const Image want = read_png(ref.string());
  ASSERT_EQ(want.width, img.width);
  ASSERT_EQ(want.height, img.height);
  Image diff = want;
  long long bad = 0;
  int worst = 0;
  for (std::size_t p = 0; p < want.rgb.size(); p += 3) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(img.rgb[p + c]) - int(want.rgb[p + c])));
    worst = std::max(worst, d);
    const bool off = d > kChannelTolerance;
    bad += off;
    const auto grey = static_cast<std::uint8_t>((want.rgb[p] + want.rgb[p + 1] + want.rgb[p + 2]) / 9);
    diff.rgb[p] = off ? 255 : grey;
    diff.rgb[p + 1] = off ? 0 : grey;
    diff.rgb[p + 2] = off ? 0 : grey;
  }
  const double fraction = static_cast<double>(bad) / (want.width * want.height);
  if (fraction > kBadFractionAllowed) {
    const fs::path d = output_dir() / (name + "_diff.png");
    write_png(d.string(), diff);
    ADD_FAILURE() << name << ": " << bad << " pixels differ from the reference by more than " << kChannelTolerance
                  << " (worst " << worst << "); picture " << out << ", differences in red " << d;
  }
}

TEST(RenderReference, HandMadeWalls) {
  Headless h(kW, kH);
  expect_matches_reference(h.render(hand_made(), fixed_scale(0.8)), "hand_made_walls");
}

TEST(RenderReference, PackingRattlersMagma) {
  Headless h(800, 450);
  RenderOptions o;
  o.colormap = "magma";
  o.color_by = ColorBy::Rattlers;
  o.title = "synthetic";
  expect_matches_reference(h.render(synthetic_packing(500, false, 11), o), "packing_rattlers_magma");
}

TEST(RenderReference, PeriodicContactsCividis) {
  Headless h(640, 480);
  RenderOptions o;
  o.colormap = "cividis";
  o.color_by = ColorBy::Contacts;
  o.force_scale = ForceScale::parse("p95");
  o.title = "periodic";
  expect_matches_reference(h.render(synthetic_packing(300, true, 5, 1.0), o), "periodic_contacts_cividis");
}

// --- pieces ----------------------------------------------------------------------

TEST(RenderPieces, ColourMapsAreCompiledIn) {
  const auto names = colormap_names();
  for (const char* n : {"viridis", "magma", "cividis"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const Colormap& v = colormap("viridis");
  EXPECT_EQ(v.entries().size(), 256u);
  const auto first = csv_colour("viridis", 0);
  EXPECT_TRUE(close({v.entries()[0].r, v.entries()[0].g, v.entries()[0].b}, first, 0));
  try {
    colormap("jet");
    ADD_FAILURE() << "jet is not there";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("viridis"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Colormap::index(-1), 0);
  EXPECT_EQ(Colormap::index(2), 255);
  EXPECT_EQ(Colormap::index(0.6), 153);
}

TEST(RenderPieces, ForceScaleParses) {
  EXPECT_EQ(ForceScale::parse("auto").mode, ForceScale::Mode::Max);
  EXPECT_EQ(ForceScale::parse("p95").mode, ForceScale::Mode::Percentile);
  EXPECT_EQ(ForceScale::parse("0.25").mode, ForceScale::Mode::Fixed);
  EXPECT_DOUBLE_EQ(ForceScale::parse("0.25").value, 0.25);
  for (const char* bad : {"", "-1", "0", "p0", "p101", "lots", "1e999"})
    EXPECT_THROW(ForceScale::parse(bad), std::invalid_argument) << bad;
  Snapshot s = hand_made();
  EXPECT_FLOAT_EQ(static_cast<float>(ForceScale::parse("auto").resolve(s)), 0.6f);
  EXPECT_FLOAT_EQ(static_cast<float>(ForceScale::parse("p50").resolve(s)), 0.2f);
}

TEST(RenderPieces, FontHasNuAndAscii) {
  FontAtlas f(2);
  EXPECT_EQ(f.line_height(), 26.0f);
  const Glyph nu = f.glyph(0x03BD), v = f.glyph('v'), q = f.glyph('?');
  EXPECT_TRUE(nu.visible);
  EXPECT_EQ(nu.advance, v.advance);
  EXPECT_NE(nu.u0, q.u0) << "nu is its own glyph, not the fallback";
  EXPECT_EQ(decode_utf8("a\xCE\xBD"), std::u32string(U"a\u03BD"));
  EXPECT_EQ(decode_utf8("\xFF"), std::u32string(U"\uFFFD"));
}

// A context that reports OpenGL 3.2: load_gl refuses it by name.
void fake_get_integerv(GLenum e, GLint* v) { *v = e == GL_MAJOR_VERSION ? 3 : e == GL_MINOR_VERSION ? 2 : 0; }
GLenum fake_get_error() { return GL_NO_ERROR; }
const GLubyte* fake_get_string(GLenum e) {
  return reinterpret_cast<const GLubyte*>(e == GL_VERSION ? "3.2 (fake)" : "fake renderer");
}
void fake_unused() {}
void* fake_loader(const char* name) {
  if (!std::strcmp(name, "glGetIntegerv")) return reinterpret_cast<void*>(&fake_get_integerv);
  if (!std::strcmp(name, "glGetError")) return reinterpret_cast<void*>(&fake_get_error);
  if (!std::strcmp(name, "glGetString")) return reinterpret_cast<void*>(&fake_get_string);
  return reinterpret_cast<void*>(&fake_unused);
}
void* fake_loader_without_instancing(const char* name) {
  return std::strcmp(name, "glDrawArraysInstanced") ? fake_loader(name) : nullptr;
}

TEST(RenderGl, OlderThan33IsRefusedWithAMessage) {
  try {
    load_gl(&fake_loader);
    ADD_FAILURE() << "3.2 accepted";
  } catch (const GraphicsError& e) {
    EXPECT_NE(std::string(e.what()).find("3.2 (fake)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("needs OpenGL 3.3"), std::string::npos) << e.what();
  }
  try {
    load_gl(&fake_loader_without_instancing);
    ADD_FAILURE() << "a context without glDrawArraysInstanced accepted";
  } catch (const GraphicsError& e) {
    EXPECT_NE(std::string(e.what()).find("glDrawArraysInstanced"), std::string::npos) << e.what();
  }
}

TEST(RenderGl, OsMesaGivesACoreContextOf33OrNewer) {
  Headless h(16, 16);
  EXPECT_TRUE(h.gl().major > 3 || (h.gl().major == 3 && h.gl().minor >= 3)) << h.gl().version;
}

TEST(RenderGl, SizesOfZeroOrBeyondTheLimitsAreRefused) {
  EXPECT_THROW(Headless(0, 10), SizeError);
  EXPECT_THROW(Headless(10, 0), SizeError);
  try {
    Headless h(1 << 20, 10);
    ADD_FAILURE() << "a 1048576-pixel-wide picture accepted";
  } catch (const SizeError& e) {
    EXPECT_NE(std::string(e.what()).find("GL_MAX_RENDERBUFFER_SIZE"), std::string::npos) << e.what();
  }
  Headless tiny(1, 1);  // tiny is fine, if not much to look at
  EXPECT_EQ(tiny.render(hand_made(), RenderOptions{}).rgb.size(), 3u);
}

TEST(RenderGl, MissingOsMesaSaysWhatToInstall) {
  ::setenv("GRANULAR_OSMESA_LIBRARY", "libdoesnotexist.so", 1);
  try {
    OsMesaContext c;
    ADD_FAILURE() << "no error without OSMesa";
  } catch (const GraphicsError& e) {
    EXPECT_NE(std::string(e.what()).find("libdoesnotexist.so"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("apt-get install libosmesa6"), std::string::npos) << e.what();
  }
  ::unsetenv("GRANULAR_OSMESA_LIBRARY");
}

TEST(RenderPng, UnwritablePathIsAnOutputError) {
  Image img;
  img.width = img.height = 1;
  img.rgb = {1, 2, 3};
  try {
    write_png("/proc/version/x.png", img);
    ADD_FAILURE() << "wrote into /proc";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    EXPECT_NE(std::string(e.what()).find("/proc/version/x.png"), std::string::npos) << e.what();
  }
  const fs::path p = output_dir() / "roundtrip.png";
  write_png(p.string(), img);
  const Image back = read_png(p.string());
  EXPECT_EQ(back.rgb, img.rgb);
}

}  // namespace
}  // namespace granular::render::testing
