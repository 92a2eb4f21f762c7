// Binary collisions against the closed forms of docs/physics.md ("Binary collision:
// closed forms for tests"), through the whole World::step() pipeline: free-free
// head-on pairs of mass ratios 1:1, 0.2:2.19 and 1:4 (also along an oblique line)
// and a free grain hitting a bottom-row wall particle (straight down and at 75
// degrees), with and without the non-attractive clamp, underdamped (gamma 1, 1.5)
// and overdamped, for every DampingVelocity scheme at dt = t_ref/50 and t_ref/200.
//
// What is measured, per collision:
//  - e_n = -v_n(after) / v_n(before), v_n = (v_i - v_j) . n, once the grains are
//    apart (no force acts any more, so v_n is constant);
//  - the contact duration. Without the clamp: from the time the overlap becomes
//    positive to the time it returns to 0. With the clamp: until the unclamped
//    force k delta - gamma m_ij v_n reaches 0 (after that the clamp holds the force
//    at 0 while the grains drift apart). Both crossing times are found by linear
//    interpolation between the two steps that bracket them: the approach is
//    force-free (exact), and the interpolation error at the exit is O(dt^2), below
//    every scheme's own error. The plain count "steps with overlap > 0 (force > 0
//    with the clamp), times dt" is checked too; it is only good to one step;
//  - the tangential relative velocity, which a frictionless head-on collision
//    never creates.
//
// Free-wall contacts: a wall particle never moves, so the closed forms apply with
// the free grain's own mass as inertia and the dashpot coefficient gamma m_ij,
// m_ij from the wall's mass 1 (see reference() below).
//
// Tolerances. dt = t_ref / N, t_ref = t_col of the pair (pi / omega0 when
// overdamped). The half-step scheme gives the dashpot a velocity dt/2 old: its
// error is first order, C / N; Predicted and Corrected are second order, C / N^2;
// each C is about three times the largest error measured here (see bound()).
// The contact begins at mid-step in the order tests, see OnsetPhase for why. A
// wrong closed form, a wrong reduced mass, a missing or doubled dashpot, the seed's
// per-component damping, or a clamp that clamps the wrong sign all move e_n by far
// more than these bounds at N = 200.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "granular/contact_law.hpp"
#include "granular/world.hpp"
#include "neighbour_list.hpp"
#include "walls.hpp"

namespace {

using granular::Box;
using granular::collision_closed_form;
using granular::ContactLaw;
using granular::DampingVelocity;
using granular::GrainKind;
using granular::State;
using granular::World;
using granular::WorldSettings;

constexpr double kPi = 3.14159265358979323846;

// Radius of a grain of mass m under the default mass rule m = (R / 0.5)^2.
double radius_of_mass(double m) { return 0.5 * std::sqrt(m); }

struct Pair {
  World world;
  int i = 0, j = 1;  // n points from j to i
  double m_ij = 0.0;
};

// Two free grains in a large periodic box, approaching head-on along the direction
// at angle_deg to x with relative speed v0 (centre-of-mass frame), a gap apart.
// Oblique directions catch a dashpot that damps the velocity components
// separately (the seed's Appendix B) instead of the normal projection.
Pair make_free_pair(double m_i, double m_j, const WorldSettings& ws, double v0, double gap, double angle_deg) {
  State s;
  s.resize(2);
  s.n_free = 2;
  const double r_i = radius_of_mass(m_i), r_j = radius_of_mass(m_j);
  const double d = r_i + r_j + gap;
  const double c = std::cos(angle_deg * kPi / 180.0), sn = std::sin(angle_deg * kPi / 180.0);
  s.x[0] = 10.0 + 0.5 * d * c, s.x[1] = 10.0 - 0.5 * d * c;
  s.y[0] = 10.0 + 0.5 * d * sn, s.y[1] = 10.0 - 0.5 * d * sn;
  const double v_i = -v0 * m_j / (m_i + m_j), v_j = v0 * m_i / (m_i + m_j);
  s.vx[0] = v_i * c, s.vy[0] = v_i * sn;
  s.vx[1] = v_j * c, s.vy[1] = v_j * sn;
  s.radius[0] = r_i, s.radius[1] = r_j;
  s.mass[0] = m_i, s.mass[1] = m_j;
  s.inv_mass[0] = 1.0 / m_i, s.inv_mass[1] = 1.0 / m_j;
  Box box;
  box.periodic_y = true;
  box.width = 20.0;
  box.height = 20.0;
  const double m_ij = m_i * m_j / (m_i + m_j);
  return Pair{World(s, box, ws), 0, 1, m_ij};
}

// One free grain moving (no gravity) onto the bottom-row wall particle at
// (5.5, 0), head-on along the direction at angle_deg to x (90: straight down), in
// a tall box. Wall particles have mass 1 and never move. At 75 degrees and more
// the grain never reaches the neighbouring wall particles.
Pair make_wall_pair(double m, const WorldSettings& ws, double v0, double gap, double angle_deg) {
  Box box;
  box.periodic_y = false;
  box.width = 10.0;
  box.y_bottom = 0.0;
  box.y_top = 30.0;
  State s;
  s.resize(1);
  s.n_free = 1;
  const double r = radius_of_mass(m);
  const double c = std::cos(angle_deg * kPi / 180.0), sn = std::sin(angle_deg * kPi / 180.0);
  const double d = r + box.wall_radius + gap;
  s.radius[0] = r;
  s.mass[0] = m;
  s.inv_mass[0] = 1.0 / m;
  s.x[0] = 5.5 + d * c;  // pitch 1, the first wall particle at x = 0.5
  s.y[0] = d * sn;
  s.vx[0] = -v0 * c;
  s.vy[0] = -v0 * sn;
  granular::append_wall_rows(s, box, 1.0, 1.0);
  int below = -1;
  for (int k = s.n_free; k < s.size(); ++k)
    if (s.kind[k] == GrainKind::Bottom && std::abs(s.x[k] - 5.5) < 1e-12) below = k;
  EXPECT_GE(below, 0);
  const double m_ij = m * 1.0 / (m + 1.0);
  return Pair{World(s, box, ws), 0, below, m_ij};
}

struct Measured {
  double e_n = NAN;
  double duration = NAN;        // interpolated
  double duration_count = NAN;  // steps with overlap > 0 (or force > 0) times dt
  bool touched = false, separated = false;
  double final_overlap = NAN, final_vn = NAN, vn_before = NAN, max_vt = 0.0;
  double min_overlap_in_contact = INFINITY;  // over steps after first touch
  int wall_moves = 0;                        // steps where a wall particle moved
};

struct Geometry {
  double overlap, vn, unclamped_force;
  double vt;  // tangential relative velocity: stays 0 in a head-on collision without friction
};

Geometry geometry(const World& w, int i, int j, double m_ij) {
  const State& s = w.state();
  const Box& b = w.box();
  const double dx = granular::minimum_image(s.x[i] - s.x[j], b.width);
  double dy = s.y[i] - s.y[j];
  if (b.periodic_y) dy = granular::minimum_image(dy, b.height);
  const double r = std::sqrt(dx * dx + dy * dy);
  const double nx = dx / r, ny = dy / r;
  const double vn = (s.vx[i] - s.vx[j]) * nx + (s.vy[i] - s.vy[j]) * ny;
  const double vt = -(s.vx[i] - s.vx[j]) * ny + (s.vy[i] - s.vy[j]) * nx;
  const double overlap = s.radius[i] + s.radius[j] - r;
  const auto& law = w.settings().law;
  return {overlap, vn, law.k_n * overlap - law.gamma_n * m_ij * vn, vt};
}

// Runs until the pair has separated (or max_time passed) and measures the collision.
Measured run_collision(Pair& p, double max_time) {
  Measured out;
  World& w = p.world;
  const bool clamp = w.settings().law.non_attractive;
  const double dt = w.settings().dt;
  Geometry g = geometry(w, p.i, p.j, p.m_ij);
  out.vn_before = g.vn;
  double t_in = NAN, t_out = NAN;
  long long count = 0;
  const double wall_x = w.state().x[p.j], wall_y = w.state().y[p.j];
  const bool wall = p.j >= w.state().n_free;
  const long long max_steps = static_cast<long long>(max_time / dt) + 1;
  bool force_gone = false;
  for (long long n = 0; n < max_steps; ++n) {
    const Geometry prev = g;
    const double t_prev = w.time();
    w.step();
    g = geometry(w, p.i, p.j, p.m_ij);
    out.max_vt = std::max(out.max_vt, std::abs(g.vt));
    if (wall && (w.state().x[p.j] != wall_x || w.state().y[p.j] != wall_y)) ++out.wall_moves;
    if (!out.touched) {
      if (g.overlap > 0.0) {
        out.touched = true;
        t_in = t_prev + dt * (-prev.overlap) / (g.overlap - prev.overlap);
      } else {
        continue;
      }
    }
    out.min_overlap_in_contact = std::min(out.min_overlap_in_contact, g.overlap);
    if (!clamp) {
      if (g.overlap > 0.0) {
        ++count;
      } else if (std::isnan(t_out)) {
        t_out = t_prev + dt * prev.overlap / (prev.overlap - g.overlap);
        out.separated = true;
      }
    } else {
      if (!force_gone) {
        if (g.unclamped_force > 0.0 && g.overlap > 0.0) {
          ++count;
        } else {
          force_gone = true;
          if (g.overlap > 0.0 || prev.overlap > 0.0)
            t_out = t_prev + dt * prev.unclamped_force / (prev.unclamped_force - g.unclamped_force);
        }
      }
      if (force_gone && g.overlap <= 0.0) out.separated = true;
    }
    // Apart: a few more steps to be sure the velocities no longer change.
    if (out.separated && g.overlap < 0.0 && w.time() > t_in + 1.0) break;
  }
  out.final_overlap = g.overlap;
  out.final_vn = g.vn;
  if (out.separated) out.e_n = -g.vn / out.vn_before;
  out.duration = t_out - t_in;
  out.duration_count = count * dt;
  return out;
}

WorldSettings settings(double gamma, bool clamp, DampingVelocity d, double dt) {
  WorldSettings ws;
  ws.law = ContactLaw{1.0, gamma, clamp};
  ws.dt = dt;
  ws.damping = d;
  ws.skin = 0.3;
  return ws;
}

const char* name(DampingVelocity d) {
  switch (d) {
    case DampingVelocity::HalfStep: return "half-step";
    case DampingVelocity::Predicted: return "predicted";
    case DampingVelocity::Corrected: return "corrected";
  }
  return "?";
}

struct Case {
  const char* label;
  bool wall;
  double m_i, m_j;  // m_j unused for a wall (mass 1)
  double angle_deg;  // direction of approach
};

const Case kCases[] = {
    {"free 1:1", false, 1.0, 1.0, 0.0},
    {"free 0.2:2.19", false, 0.2, 2.19, 0.0},
    {"free 1:4", false, 1.0, 4.0, 0.0},
    {"wall m=1", true, 1.0, 1.0, 90.0},
    {"wall m=0.2", true, 0.2, 1.0, 90.0},
    {"free 1:4 at 30deg", false, 1.0, 4.0, 30.0},
    {"wall m=1 at 75deg", true, 1.0, 1.0, 75.0},
};


const DampingVelocity kSchemes[] = {DampingVelocity::HalfStep, DampingVelocity::Predicted,
                                    DampingVelocity::Corrected};

// The closed form the simulation must follow. docs/physics.md's closed forms are for a pair of
// reduced mass m_ij: x_i - x_j obeys m_ij d'' = -k d - gamma m_ij d'. A wall
// particle never moves, so for a free-wall contact the relative coordinate is the
// free grain's own, with inertia m, while the dashpot coefficient is still
// gamma m_ij with m_ij from the wall's mass 1 (docs/physics.md, Boundaries):
// m d'' = -k d - gamma m_ij d', i.e. the same forms with mass m and gamma m_ij / m.
granular::CollisionClosedForm reference(const Case& c, double gamma) {
  if (!c.wall) return collision_closed_form(1.0, gamma, c.m_i * c.m_j / (c.m_i + c.m_j));
  const double m_ij = c.m_i / (c.m_i + 1.0);
  return collision_closed_form(1.0, gamma * m_ij / c.m_i, c.m_i);
}

// The gamma that makes the case's effective beta = factor * omega0.
double gamma_for_beta(const Case& c, double factor) {
  if (!c.wall) {
    const double m_ij = c.m_i * c.m_j / (c.m_i + c.m_j);
    return 2.0 * factor * std::sqrt(1.0 / m_ij);
  }
  const double m_ij = c.m_i / (c.m_i + 1.0);
  return 2.0 * factor * std::sqrt(1.0 / c.m_i) * c.m_i / m_ij;
}

double t_ref(const granular::CollisionClosedForm& cf) { return cf.overdamped ? kPi / cf.omega0 : cf.t_col; }

// One collision at dt = t_ref / N. The contact begins at `phase` of a step: the
// gap closes (K + phase) steps after the start.
Measured collide(const Case& c, double gamma, bool clamp, DampingVelocity d, int N, double phase,
                 double run_for_t_ref = 20.0) {
  const auto cf = reference(c, gamma);
  const double dt = t_ref(cf) / N;
  const WorldSettings ws = settings(gamma, clamp, d, dt);
  const double v0 = 0.1, gap = v0 * (10.0 + phase) * dt;
  Pair p = c.wall ? make_wall_pair(c.m_i, ws, v0, gap, c.angle_deg)
                  : make_free_pair(c.m_i, c.m_j, ws, v0, gap, c.angle_deg);
  return run_collision(p, run_for_t_ref * t_ref(cf));
}

std::string label(const Case& c, double gamma, bool clamp, DampingVelocity d, int N) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s gamma %.3g %s %s N %d", c.label, gamma, clamp ? "clamp" : "no clamp",
                name(d), N);
  return buf;
}

// Error bounds at dt = t_ref / N, for e_n (itself O(1)) and for the duration as a
// fraction of t_ref: first order for the half step, C / N, second order for
// Predicted and Corrected, C / N^2. Each C is about three times the largest
// error times N (or N^2) measured over the cases here (under- and overdamped, both
// N): half-step e_n 0.59, T 1.9; predicted e_n 3.7, T 18; corrected e_n 0.7, T 5.6.
enum class Quantity { Restitution = 0, Duration = 1 };
double bound(DampingVelocity d, int N, Quantity q) {
  static const double C[2][3] = {{2.0, 10.0, 2.5}, {6.0, 50.0, 15.0}};
  const double c = C[static_cast<int>(q)][static_cast<int>(d)];
  return d == DampingVelocity::HalfStep ? c / N : c / (double(N) * N);
}

// Underdamped, clamp off or on: e_n and the duration against the closed forms,
// the error within the scheme's order, smaller at t_ref/200 than at t_ref/50, and
// the second-order schemes beat the half step. The contact begins at mid-step
// (see OnsetPhase below for why that matters with the clamp).
void check_underdamped(double gamma, bool clamp) {
  for (const Case& c : kCases) {
    const auto cf = reference(c, gamma);
    ASSERT_FALSE(cf.overdamped) << c.label;
    const double e_exact = clamp ? cf.restitution_clamped : cf.restitution;
    const double t_exact = clamp ? cf.t_clamped : cf.t_col;
    double err_e[3][2];
    const int Ns[2] = {50, 200};
    for (int s = 0; s < 3; ++s) {
      for (int k = 0; k < 2; ++k) {
        const int N = Ns[k];
        const double dt = t_ref(cf) / N;
        const Measured m = collide(c, gamma, clamp, kSchemes[s], N, 0.5);
        SCOPED_TRACE(label(c, gamma, clamp, kSchemes[s], N));
        ASSERT_TRUE(m.touched);
        ASSERT_TRUE(m.separated);
        EXPECT_EQ(m.wall_moves, 0);
        EXPECT_LT(m.max_vt, 1e-12) << "the normal force has a tangential part";
        err_e[s][k] = std::abs(m.e_n - e_exact);
        const double err_t = std::abs(m.duration - t_exact) / t_ref(cf);
        std::printf("[collision] %-32s e_n %.6f exact %.6f err %.2e | T %.5f exact %.5f rel err %.2e | count %.5f\n",
                    label(c, gamma, clamp, kSchemes[s], N).c_str(), m.e_n, e_exact, err_e[s][k], m.duration,
                    t_exact, err_t, m.duration_count);
        EXPECT_LE(err_e[s][k], bound(kSchemes[s], N, Quantity::Restitution));
        EXPECT_LE(err_t, bound(kSchemes[s], N, Quantity::Duration));
        // Counting steps is good to one step, plus the scheme's own error.
        EXPECT_LE(std::abs(m.duration_count - t_exact), dt + t_ref(cf) * bound(kSchemes[s], N, Quantity::Duration));
      }
    }
    SCOPED_TRACE(std::string(c.label) + (clamp ? " clamp" : " no clamp"));
    for (int s = 0; s < 3; ++s) {
      EXPECT_LT(err_e[s][1], err_e[s][0]) << name(kSchemes[s]) << ": e_n does not converge";
      // 4 times smaller dt: first order gains 4, second order 16; ask for 2 and 6.
      EXPECT_LT(err_e[s][1], err_e[s][0] / (s == 0 ? 2.0 : 6.0)) << name(kSchemes[s]) << ": order lost";
    }
    for (int k = 0; k < 2; ++k) {
      EXPECT_LT(err_e[1][k], err_e[0][k]) << "predicted does not beat half-step at N " << Ns[k];
      EXPECT_LT(err_e[2][k], err_e[0][k]) << "corrected does not beat half-step at N " << Ns[k];
    }
  }
}

TEST(Collision, UnderdampedGammaOne) { check_underdamped(1.0, false); }
TEST(Collision, UnderdampedGammaOneClamped) { check_underdamped(1.0, true); }
TEST(Collision, UnderdampedGammaOneAndAHalf) { check_underdamped(1.5, false); }
TEST(Collision, UnderdampedGammaOneAndAHalfClamped) { check_underdamped(1.5, true); }

// Overdamped (beta = 1.5 omega0), no clamp: the pair never separates (docs/physics.md:
// e_n = 0). The overlap decays as A (e^{r1 t} - e^{r2 t}), r1,2 = -beta +- Omega,
// A = v0 / (2 Omega), which stays positive; after 10 t_ref the overlap is still
// positive and the relative velocity has all but vanished (the closed form gives
// |v_n| ~ 1e-6 v0 there).
TEST(Collision, OverdampedNeverSeparatesWithoutClamp) {
  for (const Case& c : kCases) {
    const double gamma = gamma_for_beta(c, 1.5);
    const auto cf = reference(c, gamma);
    ASSERT_TRUE(cf.overdamped) << c.label;
    const double big_omega = std::sqrt(cf.beta * cf.beta - cf.omega0 * cf.omega0);
    for (DampingVelocity d : kSchemes) {
      for (int N : {50, 200}) {
        SCOPED_TRACE(label(c, gamma, false, d, N));
        const double dt = t_ref(cf) / N;
        const WorldSettings ws = settings(gamma, false, d, dt);
        const double v0 = 0.1, gap = v0 * 10.5 * dt;
        Pair p = c.wall ? make_wall_pair(c.m_i, ws, v0, gap, c.angle_deg)
                        : make_free_pair(c.m_i, c.m_j, ws, v0, gap, c.angle_deg);
        const double t_in = 10.5 * dt;
        double min_overlap = INFINITY, overlap_at_3 = NAN, t_at_3 = NAN;
        Geometry g{};
        const long long steps = static_cast<long long>(10.0 * N) + 11;
        for (long long n = 0; n < steps; ++n) {
          p.world.step();
          g = geometry(p.world, p.i, p.j, p.m_ij);
          if (p.world.time() > t_in + dt) min_overlap = std::min(min_overlap, g.overlap);
          if (std::isnan(overlap_at_3) && p.world.time() >= t_in + 3.0 * t_ref(cf))
            overlap_at_3 = g.overlap, t_at_3 = p.world.time() - t_in;
        }
        EXPECT_GT(min_overlap, 0.0) << "the overdamped pair separated without the clamp";
        EXPECT_LT(std::abs(g.vn), 1e-4 * v0);
        const double r1 = -cf.beta + big_omega, r2 = -cf.beta - big_omega;
        const double exact = v0 / (2.0 * big_omega) * (std::exp(r1 * t_at_3) - std::exp(r2 * t_at_3));
        const double rel = std::abs(overlap_at_3 / exact - 1.0);
        std::printf("[overdamped] %-40s overlap(3 t_ref) %.6e exact %.6e rel err %.2e  final |v_n|/v0 %.1e\n",
                    label(c, gamma, false, d, N).c_str(), overlap_at_3, exact, rel, std::abs(g.vn) / v0);
        // The slow decay rate r1 is itself off by O(dt) (half step) or O(dt^2), and
        // the error grows with r1 t = 1.1 pi here: the duration bounds, times 3.
        EXPECT_LE(rel, 3.0 * bound(d, N, Quantity::Duration));
      }
    }
  }
}

// The force zero crossing of the overdamped solution: k d + gamma m d' = 0 with
// d = A (e^{r1 t} - e^{r2 t}) gives e^{(r1 - r2) t} = (r2 / r1)^2, so
// t_f = ln((beta + Omega) / (beta - Omega)) / Omega; it tends to 2 / beta at
// critical damping, where the underdamped form (pi - 2 atan(beta/omega)) / omega
// tends to the same value.
double overdamped_force_zero_time(double beta, double omega0) {
  const double big_omega = std::sqrt(beta * beta - omega0 * omega0);
  return std::log((beta + big_omega) / (beta - big_omega)) / big_omega;
}

// Overdamped with the clamp: the pair separates with docs/physics.md's
// e_n = exp[-(beta/Omega) ln((beta+Omega)/(beta-Omega))], when the force reaches
// 0 at t_f above.
TEST(Collision, OverdampedClampedRestitution) {
  for (const Case& c : kCases) {
    const double gamma = gamma_for_beta(c, 1.5);
    const auto cf = reference(c, gamma);
    ASSERT_TRUE(cf.overdamped) << c.label;
    const double t_f = overdamped_force_zero_time(cf.beta, cf.omega0);
    double err_e[3][2];
    for (int s = 0; s < 3; ++s) {
      const int Ns[2] = {50, 200};
      for (int k = 0; k < 2; ++k) {
        const int N = Ns[k];
        SCOPED_TRACE(label(c, gamma, true, kSchemes[s], N));
        const Measured m = collide(c, gamma, true, kSchemes[s], N, 0.5);
        ASSERT_TRUE(m.separated);
        err_e[s][k] = std::abs(m.e_n - cf.restitution_clamped);
        const double err_t = std::abs(m.duration - t_f) / t_ref(cf);
        std::printf("[overdamped] %-40s e_n %.6f exact %.6f err %.2e | T %.5f exact %.5f rel err %.2e\n",
                    label(c, gamma, true, kSchemes[s], N).c_str(), m.e_n, cf.restitution_clamped, err_e[s][k],
                    m.duration, t_f, err_t);
        EXPECT_LE(err_e[s][k], bound(kSchemes[s], N, Quantity::Restitution));
        EXPECT_LE(err_t, bound(kSchemes[s], N, Quantity::Duration));
      }
      EXPECT_LT(err_e[s][1], err_e[s][0]) << c.label << " " << name(kSchemes[s]) << ": no convergence";
    }
  }
}

// contact_law.hpp's t_clamped for an overdamped pair must be the force-zero time
// that the simulation shows (OverdampedClampedRestitution checks the simulation
// against the formula above). This test found the engine once returning half of
// it, ln((beta+Omega)/(beta-Omega)) / (2 Omega), and 1/beta at critical damping.
TEST(Collision, ClosedFormClampedDurationOverdamped) {
  for (double gamma : {3.0, 4.0, 8.0}) {
    const auto cf = collision_closed_form(1.0, gamma, 0.5);
    ASSERT_TRUE(cf.overdamped);
    EXPECT_NEAR(cf.t_clamped, overdamped_force_zero_time(cf.beta, cf.omega0), 1e-12) << "gamma " << gamma;
  }
  // Critical damping, beta = omega0: the limit of both branches is 2 / beta.
  const auto crit = collision_closed_form(1.0, 2.0 * std::sqrt(2.0), 0.5);
  EXPECT_NEAR(crit.t_clamped, 2.0 / crit.beta, 1e-9);
  // Continuity across critical damping: just below it the underdamped branch
  // gives ~2/beta, just above it the overdamped one must too.
  const auto below = collision_closed_form(1.0, 2.0 * std::sqrt(2.0) * (1.0 - 1e-7), 0.5);
  const auto above = collision_closed_form(1.0, 2.0 * std::sqrt(2.0) * (1.0 + 1e-7), 0.5);
  EXPECT_NEAR(below.t_clamped, above.t_clamped, 1e-3);
  // And a simulation: free 1:1, beta = 1.5 omega0, corrected, N = 200.
  const Case& c = kCases[0];
  const double g = gamma_for_beta(c, 1.5);
  const auto cf = reference(c, g);
  const Measured m = collide(c, g, true, DampingVelocity::Corrected, 200, 0.5);
  EXPECT_NEAR(m.duration, cf.t_clamped, bound(DampingVelocity::Corrected, 200, Quantity::Duration) * t_ref(cf));
}

// Where in a step the contact begins matters. The dashpot force jumps from 0 to
// gamma m_ij |v_n| when the grains touch, and a fixed-step scheme effectively
// switches it on at a step boundary, half a step off on average: an O(gamma dt)
// impulse error that depends on the onset phase. Without the clamp the matching
// jump at the end of the contact (the dashpot's attraction at delta = 0) cancels
// its first-order part; with the clamp the contact ends with the force at 0, no
// jump, and nothing cancels, so with the clamp every scheme is first order in e_n
// for a general onset phase (and second order only at mid-step, as checked above).
// Checked here: for all phases the error is within a first-order bound that
// shrinks with dt; and Corrected without the clamp stays second order for all.
TEST(Collision, OnsetPhase) {
  const Case* cases[] = {&kCases[0], &kCases[2], &kCases[3]};
  for (const Case* c : cases) {
    for (double gamma : {1.0, 1.5}) {
      const auto cf = reference(*c, gamma);
      for (DampingVelocity d : kSchemes) {
        double worst[2] = {0.0, 0.0}, worst_free[2] = {0.0, 0.0};
        const int Ns[2] = {50, 200};
        for (int k = 0; k < 2; ++k) {
          for (int q = 1; q < 8; ++q) {
            const double phase = q / 8.0;
            const Measured mc = collide(*c, gamma, true, d, Ns[k], phase);
            worst[k] = std::max(worst[k], std::abs(mc.e_n - cf.restitution_clamped));
            const Measured mf = collide(*c, gamma, false, d, Ns[k], phase);
            worst_free[k] = std::max(worst_free[k], std::abs(mf.e_n - cf.restitution));
          }
        }
        SCOPED_TRACE(std::string(c->label) + " gamma " + std::to_string(gamma) + " " + name(d));
        std::printf("[onset phase] %-12s gamma %.1f %-9s  worst e_n error over phases: clamp %.2e (N 50) %.2e "
                    "(N 200); no clamp %.2e (N 50) %.2e (N 200)\n",
                    c->label, gamma, name(d), worst[0], worst[1], worst_free[0], worst_free[1]);
        // First order, C / N with C about three times the largest measured (0.9).
        for (int k = 0; k < 2; ++k) EXPECT_LE(worst[k], 2.5 / Ns[k]);
        EXPECT_LT(worst[1], worst[0] / 2.5) << "clamped e_n does not converge at first order";
        if (d != DampingVelocity::Predicted) {
          for (int k = 0; k < 2; ++k)
            EXPECT_LE(worst_free[k], bound(d, Ns[k], Quantity::Restitution)) << "N " << Ns[k];
        }
      }
    }
  }
}

}  // namespace
