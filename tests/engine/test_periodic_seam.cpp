// The periodic seam is invisible: a pair straddling x = 0 = W (and y = 0 = H in a
// fully periodic box, and both at a corner) feels exactly the forces of the same
// pair translated into the middle of the box, and moves the same way through a
// whole collision. Distances use the minimum image (docs/physics.md, Boundaries), so
// the only differences allowed are round-off in the separations, ~1e-15.
#include <gtest/gtest.h>

#include <cmath>

#include "granular/world.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"

namespace {

using granular::Box;
using granular::ContactLaw;
using granular::DampingVelocity;
using granular::State;
using granular::World;
using granular::WorldSettings;

double wrap(double v, double L) { return v - L * std::floor(v / L); }

// A touching, moving pair: grain 0 at (x0, y0), grain 1 at (x1, y1), both wrapped.
State pair_state(double x0, double y0, double x1, double y1, const Box& box) {
  State s;
  s.resize(2);
  s.n_free = 2;
  s.x[0] = wrap(x0, box.width), s.x[1] = wrap(x1, box.width);
  s.y[0] = box.periodic_y ? wrap(y0, box.height) : y0;
  s.y[1] = box.periodic_y ? wrap(y1, box.height) : y1;
  s.radius[0] = 0.3, s.radius[1] = 0.35;
  s.mass[0] = 0.36, s.mass[1] = 0.49;
  s.inv_mass = 1.0 / s.mass;
  s.vx[0] = -0.07, s.vy[0] = 0.02;  // approaching: grain 0 sits right of grain 1 across the seam
  s.vx[1] = 0.05, s.vy[1] = -0.01;
  return s;
}

struct Forces {
  double fx0, fy0, fx1, fy1, potential, dissipation;
  long long contacts;
};

Forces forces_of(State s, const Box& box, const ContactLaw& law) {
  granular::NeighbourList list;
  list.build(s, box, 0.3);
  const auto t = granular::compute_contact_forces(s, box, list, law, s.vx, s.vy, true);
  return {s.fx[0], s.fy[0], s.fx[1], s.fy[1], t.potential, t.dissipation, t.contacts};
}

void expect_same(const Forces& a, const Forces& b) {
  EXPECT_EQ(a.contacts, 1);
  EXPECT_EQ(b.contacts, 1);
  const double scale = std::hypot(a.fx0, a.fy0);
  EXPECT_GT(scale, 1e-3);
  EXPECT_NEAR(a.fx0, b.fx0, 1e-13);
  EXPECT_NEAR(a.fy0, b.fy0, 1e-13);
  EXPECT_NEAR(a.fx1, b.fx1, 1e-13);
  EXPECT_NEAR(a.fy1, b.fy1, 1e-13);
  EXPECT_NEAR(a.potential, b.potential, 1e-14);
  EXPECT_NEAR(a.dissipation, b.dissipation, 1e-14);
  // Newton's third law across the seam too.
  EXPECT_NEAR(a.fx0, -a.fx1, 1e-15);
  EXPECT_NEAR(a.fy0, -a.fy1, 1e-15);
}

// The brief's pair: x = 0.2 and x = W - 0.3 (0.5 apart through the seam; touching
// radii 0.3 + 0.35 = 0.65), against the same pair in the middle of the box.
TEST(PeriodicSeam, PairAcrossXSeamWithWalls) {
  Box box;
  box.periodic_y = false;
  box.width = 10.0;
  box.y_bottom = 0.0;
  box.y_top = 10.0;
  for (bool clamp : {false, true}) {
    const ContactLaw law{1.0, 1.2, clamp};
    const Forces seam = forces_of(pair_state(0.2, 5.0, 10.0 - 0.3, 4.9, box), box, law);
    const Forces middle = forces_of(pair_state(5.2, 5.0, 4.7, 4.9, box), box, law);
    expect_same(seam, middle);
    // Grain 0 is pushed to +x, away from grain 1 on the far side of the seam.
    EXPECT_GT(seam.fx0, 0.0);
  }
}

TEST(PeriodicSeam, PairAcrossXAndYSeamsInPeriodicBox) {
  Box box;
  box.periodic_y = true;
  box.width = 10.0;
  box.height = 8.0;
  const ContactLaw law{1.0, 1.2, false};
  const Forces middle = forces_of(pair_state(5.2, 4.1, 4.7, 3.8, box), box, law);
  // Across x, across y, and across the corner (both seams at once).
  const Forces across_x = forces_of(pair_state(0.2, 4.1, -0.3, 3.8, box), box, law);
  const Forces across_y = forces_of(pair_state(5.2, 0.1, 4.7, -0.2, box), box, law);
  const Forces corner = forces_of(pair_state(0.2, 0.1, -0.3, -0.2, box), box, law);
  {
    SCOPED_TRACE("across x");
    expect_same(across_x, middle);
  }
  {
    SCOPED_TRACE("across y");
    expect_same(across_y, middle);
  }
  {
    SCOPED_TRACE("corner");
    expect_same(corner, middle);
  }
}

// A whole collision through the seam, stepped by World, tracks the collision in
// the middle of the box step by step: same separations, same velocities. Grain 0
// crosses the seam before the contact and again after the bounce (positions wrap
// into [0, W)).
TEST(PeriodicSeam, CollisionThroughTheSeamMatchesTheMiddle) {
  for (bool periodic_y : {false, true}) {
    Box box;
    box.periodic_y = periodic_y;
    box.width = 10.0;
    if (periodic_y) {
      box.height = 8.0;
    } else {
      box.y_bottom = 0.0;
      box.y_top = 10.0;
    }
    WorldSettings ws;
    ws.law = ContactLaw{1.0, 1.0, false};
    ws.dt = 0.01;
    ws.damping = DampingVelocity::Corrected;
    // Start 0.1 apart (not touching yet) across the seam(s) and in the middle.
    const double yc = periodic_y ? 0.05 : 5.0;
    World seam(pair_state(0.05, yc + 0.1, -0.7, yc - 0.1, box), box, ws);
    World middle(pair_state(5.05, 4.1, 4.3, 3.9, box), box, ws);
    bool touched = false;
    int crossings = 0;
    double worst = 0.0;
    double x_prev[2] = {seam.state().x[0], seam.state().x[1]};
    for (int n = 0; n < 4000; ++n) {
      seam.step();
      middle.step();
      const State& a = seam.state();
      const State& b = middle.state();
      for (int i = 0; i < 2; ++i) {
        if (std::abs(a.x[i] - x_prev[i]) > 0.5 * box.width) ++crossings;
        x_prev[i] = a.x[i];
        ASSERT_GE(a.x[i], 0.0);
        ASSERT_LT(a.x[i], box.width);
        if (periodic_y) {
          ASSERT_GE(a.y[i], 0.0);
          ASSERT_LT(a.y[i], box.height);
        }
      }
      const double dxa = granular::minimum_image(a.x[0] - a.x[1], box.width);
      const double dxb = b.x[0] - b.x[1];
      double dya = a.y[0] - a.y[1];
      if (periodic_y) dya = granular::minimum_image(dya, box.height);
      const double dyb = b.y[0] - b.y[1];
      worst = std::max({worst, std::abs(dxa - dxb), std::abs(dya - dyb), std::abs(a.vx[0] - b.vx[0]),
                        std::abs(a.vy[1] - b.vy[1])});
      touched = touched || seam.contacts().size() == 1;
      EXPECT_EQ(seam.contacts().size(), middle.contacts().size()) << "step " << n;
    }
    SCOPED_TRACE(periodic_y ? "periodic box" : "walls");
    EXPECT_TRUE(touched);
    EXPECT_GE(crossings, 2) << "grain 0 should cross the seam and come back";
    // Round-off in the separations, carried through 4000 steps of a stable map.
    EXPECT_LT(worst, 1e-11);
    // The same momentum exchange happened: the pair bounced.
    EXPECT_GT(seam.state().vx[0], 0.0);
  }
}

}  // namespace
