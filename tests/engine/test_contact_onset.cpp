// time.contact_onset = "crossing" (contact_onset.hpp; docs/physics.md, "A contact that
// begins within a step"): the step in which a contact begins or ends integrated
// from the moment its overlap crosses zero.
//
// What a packing's contacts see is e_n averaged over where in a step they begin:
// here 16 onset phases (q + 1/2) / 16 of a step, and dt = t_col / (1.0173 N), no
// whole number of steps per contact, so the end falls anywhere in a step too.
// Measured (mean over the phases of |e_n - closed form| / e_n, N = 50 -> 100):
//  - "step": first order in every scheme, from the dashpot force's jump at the
//    step boundary instead of the crossing; its phase spread (max - min over the
//    phases) halves with dt;
//  - "crossing": the spread falls fourfold with dt in every scheme, and the mean
//    error converges at second order where the scheme is second order (predicted,
//    corrected): corrected 2.1e-4 to 9.3e-4 at N = 50, predicted 1.2e-3 to
//    6.5e-3, what the scheme itself leaves (the predicted error hardly depends on
//    the phase). 1e-5 is reached by corrected at N = 400 with gamma_n = 1, not at
//    N = 50: see CorrectedReachesTenToTheMinusFiveAtFourHundredSteps.
// A wrong sign of the impulse doubles the first-order error, a wrong crossing
// time or jump leaves part of it: each fails the order checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "granular/contact_law.hpp"
#include "granular/world.hpp"
#include "dense_packing.hpp"
#include "dilute_gas.hpp"
#include "vector_path.hpp"
#include "walls.hpp"

namespace {

using namespace granular;

struct Case {
  const char* label;
  bool wall;
  double m_i, m_j;  // m_j unused for a wall particle (mass 1)
};
const Case kCases[] = {{"free 1:1", false, 1.0, 1.0}, {"free 0.2:2.19", false, 0.2, 2.19}, {"wall m=1", true, 1.0, 1.0}};

// The closed form of the case (test_collisions.cpp, reference()): a wall particle
// never moves, so the free grain's own mass is the inertia and gamma m_ij / m the
// damping rate.
CollisionClosedForm reference(const Case& c, double gamma) {
  if (!c.wall) return collision_closed_form(1.0, gamma, reduced_mass(c.m_i, c.m_j));
  return collision_closed_form(1.0, gamma * reduced_mass(c.m_i, 1.0) / c.m_i, c.m_i);
}

// e_n of one head-on collision (along x for a free pair, straight down onto the
// bottom row for a wall) whose contact begins `phase` into a step.
double restitution(const Case& c, const WorldSettings& ws, double phase) {
  const double v0 = 0.1, gap = v0 * (10.0 + phase) * ws.dt;
  State s;
  Box box;
  int j = 1;
  if (!c.wall) {
    s.resize(2);
    s.n_free = 2;
    const double r_i = 0.5 * std::sqrt(c.m_i), r_j = 0.5 * std::sqrt(c.m_j);
    const double d = r_i + r_j + gap;
    s.x[0] = 10.0 + 0.5 * d, s.x[1] = 10.0 - 0.5 * d;
    s.y[0] = s.y[1] = 10.0;
    s.vx[0] = -v0 * c.m_j / (c.m_i + c.m_j), s.vx[1] = v0 * c.m_i / (c.m_i + c.m_j);
    s.vy[0] = s.vy[1] = 0.0;
    s.radius[0] = r_i, s.radius[1] = r_j;
    s.mass[0] = c.m_i, s.mass[1] = c.m_j;
    s.inv_mass[0] = 1.0 / c.m_i, s.inv_mass[1] = 1.0 / c.m_j;
    box.periodic_y = true;
    box.width = box.height = 20.0;
  } else {
    box.width = 10.0;
    box.y_bottom = 0.0;
    box.y_top = 30.0;
    s.resize(1);
    s.n_free = 1;
    const double r = 0.5 * std::sqrt(c.m_i);
    s.radius[0] = r, s.mass[0] = c.m_i, s.inv_mass[0] = 1.0 / c.m_i;
    s.x[0] = 5.5;  // above the wall particle at x = 5.5 (pitch 1 from 0.5)
    s.y[0] = r + box.wall_radius + gap;
    s.vx[0] = 0.0, s.vy[0] = -v0;
    append_wall_rows(s, box, 1.0, 1.0);
    for (int k = s.n_free; k < s.size(); ++k)
      if (s.kind[k] == GrainKind::Bottom && std::abs(s.x[k] - 5.5) < 1e-12) j = k;
  }
  World w(s, box, ws);
  auto normal = [&] {  // overlap and v_n along the line of centres (x or y)
    const State& t = w.state();
    const double dx = c.wall ? 0.0 : t.x[0] - t.x[j], dy = c.wall ? t.y[0] - t.y[j] : 0.0;
    const double r = std::hypot(dx, dy);
    return std::pair<double, double>{t.radius[0] + t.radius[j] - r,
                                     ((t.vx[0] - t.vx[j]) * dx + (t.vy[0] - t.vy[j]) * dy) / r};
  };
  const double before = normal().second;
  bool touched = false;
  for (int n = 0; n < 40 * 1000; ++n) {
    w.step();
    const auto [overlap, v_n] = normal();
    touched = touched || overlap > 0.0;
    if (touched && overlap < 0.0 && v_n > 0.0) {
      w.step();  // apart: nothing acts any more
      return -normal().second / before;
    }
  }
  return NAN;
}

struct PhaseErrors {
  double mean = 0.0, spread = 0.0;  // of (e_n - exact) / exact over the phases
};

PhaseErrors errors(const Case& c, double gamma, bool clamp, DampingVelocity d, ContactOnset onset, int N) {
  const auto cf = reference(c, gamma);
  const double exact = clamp ? cf.restitution_clamped : cf.restitution;
  WorldSettings ws;
  ws.law = ContactLaw{1.0, gamma, clamp};
  ws.dt = cf.t_col / N / 1.0173;
  ws.damping = d;
  ws.contact_onset = onset;
  const int phases = 16;
  double lo = INFINITY, hi = -INFINITY;
  PhaseErrors out;
  for (int q = 0; q < phases; ++q) {
    const double err = (restitution(c, ws, (q + 0.5) / phases) - exact) / exact;
    out.mean += std::abs(err) / phases;
    lo = std::min(lo, err), hi = std::max(hi, err);
  }
  out.spread = hi - lo;
  return out;
}

std::string label(const Case& c, double gamma, bool clamp, DampingVelocity d, ContactOnset o) {
  return std::string(c.label) + " gamma " + std::to_string(gamma).substr(0, 3) + (clamp ? " clamp " : " no clamp ") +
         to_string(d) + " " + to_string(o);
}

const DampingVelocity kSchemes[] = {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected};

// The order of the phase-averaged error and of the phase spread, N = 50 -> 200:
// log4 of the ratio, 1 for first order, 2 for second.
TEST(ContactOnset, PhaseAveragedRestitutionConvergesAtSecondOrder) {
  for (const Case& c : kCases)
    for (double gamma : {1.0, 1.5})
      for (bool clamp : {false, true})
        for (DampingVelocity d : kSchemes) {
          const PhaseErrors step50 = errors(c, gamma, clamp, d, ContactOnset::Step, 50);
          const PhaseErrors step200 = errors(c, gamma, clamp, d, ContactOnset::Step, 200);
          const PhaseErrors cross50 = errors(c, gamma, clamp, d, ContactOnset::Crossing, 50);
          const PhaseErrors cross200 = errors(c, gamma, clamp, d, ContactOnset::Crossing, 200);
          auto order_of = [](double coarse, double fine) { return std::log(coarse / fine) / std::log(4.0); };
          const double order_step = order_of(step50.mean, step200.mean);
          const double order = order_of(cross50.mean, cross200.mean);
          SCOPED_TRACE(label(c, gamma, clamp, d, ContactOnset::Crossing));
          std::printf("[onset] %-44s mean |err| N 50: step %.2e crossing %.2e; order step %.2f crossing %.2f; "
                      "spread N 50: step %.1e crossing %.1e\n",
                      label(c, gamma, clamp, d, ContactOnset::Crossing).c_str(), step50.mean, cross50.mean,
                      order_step, order, step50.spread, cross50.spread);
          // The phase dependence is the onset's: second order once corrected, in
          // every scheme (the half step's own first-order error is the same at
          // every phase), within 15 / N^2, twice the largest measured (3.0e-3 at
          // N = 50). The step onset's spread is first order (2.5e-2 to 8e-2 at N = 50).
          EXPECT_LE(cross50.spread, 15.0 / (50.0 * 50.0));
          EXPECT_LE(cross200.spread, 15.0 / (200.0 * 200.0));
          if (d == DampingVelocity::HalfStep) continue;
          EXPECT_GT(order, 1.7) << "mean " << cross50.mean << " -> " << cross200.mean;
          EXPECT_LT(order_step, 1.3) << "the step onset should be first order";
          EXPECT_LT(cross50.mean, step50.mean);
          // Within about twice the largest measured: corrected 9.3e-4, predicted 6.5e-3 at N = 50.
          EXPECT_LE(cross50.mean, (d == DampingVelocity::Corrected ? 2e-3 : 1.3e-2)) << "N 50";
        }
}

// The target, 1e-5 relative: what the corrected scheme leaves once the
// onset is corrected is its own second-order error, about 3e-4 at N = 50 (a
// contact that begins at mid-step, where the step onset's first-order errors
// cancel, has it too: test_collisions.cpp). It is below 1e-5 at N = 400 with
// gamma_n = 1 (measured 2.1e-6 to 5.6e-6), 25 times the target's dt.
TEST(ContactOnset, CorrectedReachesTenToTheMinusFiveAtFourHundredSteps) {
  for (const Case& c : kCases)
    for (bool clamp : {false, true}) {
      const PhaseErrors e = errors(c, 1.0, clamp, DampingVelocity::Corrected, ContactOnset::Crossing, 400);
      SCOPED_TRACE(label(c, 1.0, clamp, DampingVelocity::Corrected, ContactOnset::Crossing));
      std::printf("[onset] %-44s N 400 mean |err| %.2e\n",
                  label(c, 1.0, clamp, DampingVelocity::Corrected, ContactOnset::Crossing).c_str(), e.mean);
      EXPECT_LE(e.mean, 1e-5);
    }
}

World kicked(ContactOnset onset, double gamma, double speed, int threads = 1) {
  DensePacking d = dense_packing(400);
  std::mt19937_64 gen(7);
  std::normal_distribution<double> kick(0.0, speed);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = kick(gen), d.state.vy[i] = kick(gen);
  WorldSettings ws = d.world;
  ws.law.gamma_n = gamma;
  ws.damping = DampingVelocity::Corrected;
  ws.contact_onset = onset;
  ws.threads = threads;
  return World(d.state, d.box, ws);
}

bool same_bits(const World& a, const World& b) {
  const State &s = a.state(), &t = b.state();
  return (s.x == t.x).all() && (s.y == t.y).all() && (s.vx == t.vx).all() && (s.vy == t.vy).all();
}

// The pass corrects dashpot jumps only: without a dashpot a crossing world steps
// the step world's bits, contacts opening and closing all the while.
TEST(ContactOnset, WithoutADashpotTheBitsOfTheStepOnset) {
  World a = kicked(ContactOnset::Step, 0.0, 0.05), b = kicked(ContactOnset::Crossing, 0.0, 0.05);
  const std::size_t contacts0 = a.contacts().size();
  bool changed = false;
  for (int k = 0; k < 300; ++k) {
    a.step(), b.step();
    changed = changed || a.contacts().size() != contacts0;
  }
  EXPECT_TRUE(changed) << "no contact began or ended: the test checks nothing";
  EXPECT_TRUE(same_bits(a, b));
}

// A dilute periodic gas of 64 grains (dilute_gas.hpp).
World gas(ContactOnset onset, DampingVelocity d, double dt_fraction) {
  const DiluteGas g = dilute_gas(64);
  WorldSettings ws;
  ws.law = ContactLaw{1.0, 1.0, false};
  ws.dt = dt_fraction * smallest_pair_collision_time(g.state, ws.law);
  ws.damping = d;
  ws.contact_onset = onset;
  return World(g.state, g.box, ws);
}

// The energy ledger of a dilute gas (64 grains at nu = 0.3, about 3 collisions
// a grain in t = 30): the corrections' dashpot work is booked as dissipated, so
// the residual stays the scheme's own, second order for predicted and corrected
// (measured, dt = t_col/50 -> t_col/100: corrected 4.7e-4 -> 1.2e-4 of what was
// dissipated, the step onset's 5.3e-4 -> 1.2e-4). Left out of the books, the
// corrections would leave 1.8e-3 -> 7.1e-4, first order.
TEST(ContactOnset, GasLedgerBooksTheCorrections) {
  for (DampingVelocity d : {DampingVelocity::Predicted, DampingVelocity::Corrected}) {
    double ratio[2][2];  // [onset][dt]
    for (int o = 0; o < 2; ++o)
      for (int k = 0; k < 2; ++k) {
        World w = gas(o ? ContactOnset::Crossing : ContactOnset::Step, d, k ? 0.01 : 0.02);
        while (w.time() < 30.0) w.step();
        ratio[o][k] = std::abs(w.ledger().residual()) / w.ledger().dissipated;
      }
    SCOPED_TRACE(to_string(d));
    std::printf("[onset] gas, %s: |residual| / dissipated, dt = t_col/50 and /100: step %.2e %.2e, crossing %.2e %.2e\n",
                to_string(d), ratio[0][0], ratio[0][1], ratio[1][0], ratio[1][1]);
    EXPECT_GT(ratio[1][0] / ratio[1][1], 3.0);
    for (int k = 0; k < 2; ++k) EXPECT_LE(ratio[1][k], 1.3 * ratio[0][k]);
  }
}

// With the dashpot, in a dense packing: the trajectory differs from the step
// onset's, and every vector path (the four-lane force kernel) gives the
// baseline's bits.
TEST(ContactOnset, DampedPackingHasTheBaselinesBitsOnEveryPath) {
  World a = kicked(ContactOnset::Step, 1.0, 0.05);
  const auto saved = active_vector_path();
  ASSERT_TRUE(set_vector_path(VectorPath::Baseline));
  World base = kicked(ContactOnset::Crossing, 1.0, 0.05);
  for (int k = 0; k < 300; ++k) a.step(), base.step();
  EXPECT_FALSE(same_bits(a, base)) << "no crossing was corrected";
  for (VectorPath p : supported_vector_paths()) {
    if (p == VectorPath::Baseline) continue;
    ASSERT_TRUE(set_vector_path(p));
    World w = kicked(ContactOnset::Crossing, 1.0, 0.05);
    for (int k = 0; k < 300; ++k) w.step();
    EXPECT_TRUE(same_bits(base, w)) << vector_path_name(p);
  }
  set_vector_path(saved);
}

}  // namespace
