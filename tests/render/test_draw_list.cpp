// The draw list (draw_list.hpp) without OpenGL: what is drawn where. Periodic
// images at the seams, culling outside the view, contacts weakest first, the
// colour map's floor, highlights, the dimmed rattlers and the note line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/draw_list.hpp"
#include "render/periodic.hpp"
#include "synthetic_packing.hpp"

namespace {

using namespace granular;
using namespace granular::render;

// Two grains in a 10 x 10 periodic cell: one in the middle, one on the corner
// (crossing both seams), and a contact from the middle one to a neighbour across
// the x seam.
Snapshot two_grains(bool periodic_y) {
  Snapshot s;
  s.periodic_y = periodic_y;
  s.width = 10;
  s.height = 10;
  s.y_bottom = periodic_y ? 0.0f : -1.0f;
  s.y_top = periodic_y ? 10.0f : 11.0f;
  s.n_free = 3;
  s.x = {5.0f, 0.2f, 9.7f};
  s.y = {5.0f, 9.9f, 5.0f};
  s.radius = {0.5f, 0.5f, 0.5f};
  s.kind = {GrainKind::Free, GrainKind::Free, GrainKind::Free};
  s.contact_count = {0, 0, 1};
  s.force_sum = {0, 0, 0};
  SnapshotContact c;
  c.i = 2, c.j = 1, c.force = 0.3f, c.xi = 9.7f, c.yi = 5.0f, c.xj = 10.2f, c.yj = 5.0f;  // j seen from i
  s.contacts = {c};
  s.max_force = 0.3f;
  return s;
}

int images_at(const DrawList& l, double x, double y) {
  int k = 0;
  for (const DiskInstance& d : l.disks) k += std::abs(d.x - x) < 1e-4 && std::abs(d.y - y) < 1e-4;
  return k;
}

TEST(DrawList, GrainsAcrossTheSeamsAreDrawnOnEachSide) {
  const FontAtlas font(1);
  Style st;
  RenderOptions o;
  for (bool periodic_y : {false, true}) {
    SCOPED_TRACE(periodic_y ? "periodic" : "walls");
    const Snapshot s = two_grains(periodic_y);
    const DrawList l = build_draw_list(s, o, st, 800, 800, std::nullopt, font);
    EXPECT_EQ(images_at(l, 5.0, 5.0), 1);
    // The corner grain at x = 0.2 pokes out of x = 0: also drawn at 10.2.
    EXPECT_EQ(images_at(l, 0.2, 9.9), 1);
    EXPECT_EQ(images_at(l, 10.2, 9.9), 1);
    // In a periodic box it also pokes out of the top: drawn at y - 10 too.
    EXPECT_EQ(images_at(l, 0.2, -0.1), periodic_y ? 1 : 0);
    EXPECT_EQ(images_at(l, 10.2, -0.1), periodic_y ? 1 : 0);
    // The contact crossing x = 10 is drawn twice, shifted by the period.
    ASSERT_EQ(l.segments.size(), 2u);
    EXPECT_NEAR(std::abs(l.segments[0].x0 - l.segments[1].x0), 10.0, 1e-5);
  }
}

TEST(DrawList, WhatIsOffTheViewIsCulled) {
  const FontAtlas font(1);
  const Snapshot s = render::testing::synthetic_packing(400, true, 3);
  RenderOptions o;
  const DrawList whole = build_draw_list(s, o, Style{}, 800, 600, std::nullopt, font);
  View corner = whole.view;
  corner.scale *= 8;  // a corner of the cell, an eighth across
  const DrawList zoomed = build_draw_list(s, o, Style{}, 800, 600, corner, font);
  EXPECT_GT(zoomed.stats.culled, whole.stats.culled);
  EXPECT_LT(zoomed.disks.size(), whole.disks.size() / 10);
  const double x1 = corner.origin_x + 800 / corner.scale, y1 = corner.origin_y + 600 / corner.scale;
  for (const DiskInstance& d : zoomed.disks) {
    EXPECT_GE(d.x + d.r, corner.origin_x);
    EXPECT_LE(d.x - d.r, x1);
    EXPECT_GE(d.y + d.r, corner.origin_y);
    EXPECT_LE(d.y - d.r, y1);
  }
}

TEST(DrawList, ContactsWeakestFirstWithinTheColourMapsFloor) {
  const FontAtlas font(1);
  const Snapshot s = render::testing::synthetic_packing(300, false, 5);
  Style st;
  st.colormap_floor = 0.2f;
  const DrawList l = build_draw_list(s, RenderOptions{}, st, 800, 600, std::nullopt, font);
  ASSERT_GT(l.segments.size(), 100u);
  for (std::size_t k = 1; k < l.segments.size(); ++k) EXPECT_LE(l.segments[k - 1].t, l.segments[k].t + 1e-6f);
  for (const SegmentInstance& g : l.segments) {
    EXPECT_GE(g.t, 0.2f - 1e-6f);
    EXPECT_LE(g.t, 1.0f + 1e-6f);
  }
  EXPECT_NEAR(l.segments.back().t, 1.0f, 1e-6f);  // the largest force is the auto scale
}

TEST(DrawList, HighlightsDimmedRattlersAndTheNoteLine) {
  const FontAtlas font(1);
  Snapshot s = two_grains(true);
  s.rattler = {1, 0, 0};
  RenderOptions o;
  o.highlight_grain = 0;
  o.dim_rattlers = true;
  const DrawList plain = build_draw_list(s, RenderOptions{}, Style{}, 800, 800, std::nullopt, font);
  o.note = "at rest: |F|/<f> <= 1e-3";
  const DrawList l = build_draw_list(s, o, Style{}, 800, 800, std::nullopt, font);
  EXPECT_TRUE(plain.marks.empty());
  ASSERT_FALSE(l.marks.empty());
  EXPECT_NEAR(l.marks.front().x, 5.0, 1e-5);  // the grain
  for (const DiskInstance& d : l.disks)
    if (std::abs(d.x - 5.0f) < 1e-4f) {
      EXPECT_LT(d.rgba[3], 255) << "the rattler is not dimmed";
    }
  EXPECT_EQ(l.layout.text_lines.size(), plain.layout.text_lines.size() + 1);
  EXPECT_EQ(l.layout.text_lines.back(), o.note);
  EXPECT_GT(l.glyphs.size(), plain.glyphs.size());
}

// Photoelastic grains carry their normal loads: a contact pushes on i at the
// point towards j and on j at the point towards i; no contact segments are drawn.
TEST(DrawList, PhotoelasticGrainsCarryTheirContactLoads) {
  const FontAtlas font(1);
  Snapshot s = two_grains(false);  // contact 2 -> 1, j across the x seam, |F| = 0.3
  RenderOptions o;
  o.color_by = ColorBy::Photoelastic;
  o.force_scale.mode = ForceScale::Mode::Fixed;
  o.force_scale.value = 0.6;
  const DrawList l = build_draw_list(s, o, Style{}, 800, 800, std::nullopt, font);
  EXPECT_TRUE(l.segments.empty());
  EXPECT_TRUE(l.disks.empty());  // no wall particles in this snapshot
  auto loads_of = [&](float x, float y) {
    for (const PhotoInstance& p : l.photo)
      if (std::abs(p.x - x) < 1e-4 && std::abs(p.y - y) < 1e-4) return p;
    ADD_FAILURE() << "no photoelastic grain at " << x << ", " << y;
    return PhotoInstance{};
  };
  auto count = [](const PhotoInstance& p) {
    int k = 0;
    for (const auto& load : p.load) k += load[1] > 0;
    return k;
  };
  const PhotoInstance g2 = loads_of(9.7f, 5.0f), g1 = loads_of(0.2f, 9.9f), g0 = loads_of(5.0f, 5.0f);
  ASSERT_EQ(count(g2), 1);
  ASSERT_EQ(count(g1), 1);
  EXPECT_EQ(count(g0), 0);  // no contact: a dark grain
  auto loaded = [](const PhotoInstance& p) {
    for (const auto& load : p.load)
      if (load[1] > 0) return std::array<float, 2>{load[0], load[1]};
    return std::array<float, 2>{0, 0};
  };
  // Grain 2 is pushed from +x (its partner across the seam), grain 1 from -x.
  EXPECT_NEAR(loaded(g2)[0], 0.0, 1e-6);
  EXPECT_NEAR(loaded(g2)[1], 0.5, 1e-6);  // 0.3 / 0.6
  EXPECT_NEAR(std::cos(loaded(g1)[0]), -1.0, 1e-6);
  EXPECT_NEAR(loaded(g1)[1], 0.5, 1e-6);
  EXPECT_EQ(l.stats.disks, l.photo.size());
}

TEST(Periodicity, NearestImageSeparations) {
  const Periodicity p{10.0, true, 8.0};
  EXPECT_NEAR(p.dx(9.8, 0.1), -0.3, 1e-12);
  EXPECT_NEAR(p.dy(7.9, 0.2), -0.3, 1e-12);
  const Periodicity w{10.0, false, 0.0};
  EXPECT_NEAR(w.dy(7.9, 0.2), 7.7, 1e-12);
  int images = 0;
  for_each_image(p, -0.5, -0.5, 0.5, 0.5, [&](double, double) { ++images; });
  EXPECT_EQ(images, 4);  // a corner: itself and three shifted copies
}

}  // namespace
