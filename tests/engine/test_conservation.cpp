// Conservation laws of the integrator and of the contact law.
//
//  - gamma = 0: velocity Verlet is symplectic, so the total energy E_k + E_p of a
//    dense, hot, fully periodic packing stays within a bound set by dt and does
//    not drift over 10^6 steps.
//  - Any gamma, clamp or not: the contact forces are pairwise opposite (Newton's
//    third law), so the total momentum of a fully periodic box is conserved to
//    round-off, every Contact is the exact mirror of its swapped pair, and the sum
//    of all forces vanishes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "granular/world.hpp"
#include "forces.hpp"
#include "neighbour_list.hpp"
#include "radii.hpp"
#include "walls.hpp"

namespace {

using granular::Box;
using granular::ContactLaw;
using granular::DampingVelocity;
using granular::State;
using granular::World;
using granular::WorldSettings;

constexpr double kPi = 3.14159265358979323846;

// n_side^2 grains with seeded radii on a jittered square lattice in a fully
// periodic box sized for packing fraction nu: at nu = 0.86 about half of the
// lattice neighbours overlap. Velocities random with the given kinetic energy per
// grain, total momentum left as drawn (not zero) so that its conservation is not
// trivial.
State dense_periodic_packing(int n_side, double nu, double ke_per_grain, std::uint64_t seed, Box& box) {
  const int n = n_side * n_side;
  granular::RadiusDistribution rd;
  rd.seed = seed;
  const std::vector<double> radii = granular::draw_radii(rd, n);
  State s;
  s.resize(n);
  s.n_free = n;
  double area = 0.0;
  for (int i = 0; i < n; ++i) {
    s.radius[i] = radii[i];
    s.mass[i] = granular::grain_mass(radii[i], 0.5, granular::MassRule::Area);
    s.inv_mass[i] = 1.0 / s.mass[i];
    area += kPi * radii[i] * radii[i];
  }
  const double L = std::sqrt(area / nu);
  box.periodic_y = true;
  box.width = box.height = L;
  const double a = L / n_side;
  std::mt19937_64 gen(seed * 7919 + 13);
  std::uniform_real_distribution<double> jitter(-0.1 * a, 0.1 * a), u(-1.0, 1.0);
  for (int iy = 0; iy < n_side; ++iy)
    for (int ix = 0; ix < n_side; ++ix) {
      const int i = iy * n_side + ix;
      s.x[i] = std::fmod((ix + 0.5) * a + jitter(gen) + L, L);
      s.y[i] = std::fmod((iy + 0.5) * a + jitter(gen) + L, L);
      s.vx[i] = u(gen);
      s.vy[i] = u(gen);
    }
  double ke = 0.0;
  for (int i = 0; i < n; ++i) ke += 0.5 * s.mass[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
  const double scale = std::sqrt(ke_per_grain * n / ke);
  s.vx *= scale;
  s.vy *= scale;
  return s;
}

// gamma = 0, 10^6 steps of 64 grains at nu = 0.86 (about 2 10^4 t_col).
//
// The bound. For one harmonic contact of angular frequency omega, velocity Verlet
// conserves the shadow energy p^2/2m + (k/2) q^2 (1 - (omega dt)^2 / 4) exactly, so
// the true energy stays within (omega dt)^2 / 4 of the contact energy of a
// conserved value. In the packing the normals turn (the forces are nonlinear in
// the positions) and contacts open and close (a kink in the potential), which adds
// terms of the same order, so the bound used is B = (omega_max dt)^2, four times
// the harmonic one, with omega_max = sqrt(k / m_ij,min) = pi / t_col,min of the
// stiffest pair. At dt = t_col,min / 50 (the scenes' dt_fraction 0.02) that is
// B = (pi / 50)^2 = 3.9e-3; measured over three seeds: at most 0.5 B.
//
// No drift. The error does not grow: the last tenth of the run stays within the
// same bound as the first, and the mean energy of the last tenth differs from the
// first's by less than B / 2 (it wanders by that much, both ways, between tenths:
// the shadow energy differs from E by O(dt^2) terms that depend on the
// configuration; a secular drift would grow linearly through the run instead).
TEST(Conservation, UndampedEnergyBoundedWithoutDrift) {
  Box box;
  State s = dense_periodic_packing(8, 0.86, 0.02, 11, box);
  WorldSettings ws;
  ws.law = ContactLaw{1.0, 0.0, false};
  const double t_min = granular::smallest_pair_collision_time(s, ws.law);
  ws.dt = t_min / 50.0;
  ws.damping = DampingVelocity::HalfStep;
  ws.skin = 0.3;
  World w(s, box, ws);
  const double e0 = w.ledger().total();
  ASSERT_GT(w.ledger().potential, 0.1 * e0) << "the packing should start compressed, with overlaps";
  ASSERT_GT(w.contacts().size(), 64u);
  const double omega_dt = kPi / 50.0;
  const double bound = omega_dt * omega_dt;

  const long long total = 1'000'000, tenth = total / 10;
  double max_dev = 0.0, first_max = 0.0, last_max = 0.0, first_mean = 0.0, last_mean = 0.0;
  for (long long n = 1; n <= total; ++n) {
    w.step();
    const double e = w.ledger().total();
    const double dev = std::abs(e - e0) / e0;
    max_dev = std::max(max_dev, dev);
    if (n <= tenth) {
      first_max = std::max(first_max, dev), first_mean += e;
    } else if (n > total - tenth) {
      last_max = std::max(last_max, dev), last_mean += e;
    }
  }
  first_mean /= tenth;
  last_mean /= tenth;
  std::printf("[energy] E0 %.6g: max |E-E0|/E0 %.3e (bound %.3e); first tenth: max %.3e, mean %+.3e; last tenth: "
              "max %.3e, mean %+.3e (relative to E0); %lld list builds\n",
              e0, max_dev, bound, first_max, first_mean / e0 - 1.0, last_max, last_mean / e0 - 1.0,
              w.neighbours().builds());
  EXPECT_LE(max_dev, bound);
  EXPECT_LE(last_max, bound) << "the energy error grows";
  EXPECT_LE(std::abs(last_mean - first_mean) / e0, 0.5 * bound) << "the energy drifts";
  // The packing stayed dense and hot: contacts were made and broken throughout.
  EXPECT_GT(w.neighbours().builds(), 1000);
  EXPECT_GT(w.ledger().potential, 0.05 * e0);
}

// A compressed triangular lattice of equal grains (8 x 8, spacing 0.95: every grain
// overlaps its 6 neighbours by 0.05) vibrating with small random velocities (mean
// kinetic energy 1e-5, amplitudes ~2e-3, far below the overlap): no contact ever
// opens, so the dynamics is smooth and nearly linear, the regime where Verlet's
// shadow energy makes the error exactly second order. (In the hot disordered
// packing above, contacts open and close chaotically and the error, while bounded,
// is too irregular to show its order.)
//
// Bound: each normal mode's energy error is at most (omega dt)^2 / 4 of its
// energy. The lattice's highest frequency is below Gershgorin's bound 3 sqrt(k/m)
// (the diagonal block is sum_j k n n^T = 3k I, plus six off-diagonal blocks of
// norm k), so |E - E0| <= (3 sqrt(k/m) dt)^2 / 4 * E_vib, E_vib the energy of the
// vibration (the initial kinetic energy: the lattice starts at its equilibrium).
// Halving dt must divide the error by 4 (3.5 to 4.5 allowed; 2 = first order).
TEST(Conservation, UndampedEnergyErrorIsSecondOrder) {
  double max_err[2], e_vib = 0.0;
  const int n_side = 8;
  const double a = 0.95;
  for (int k = 0; k < 2; ++k) {
    State s;
    s.resize(n_side * n_side);
    s.n_free = n_side * n_side;
    Box box;
    box.periodic_y = true;
    box.width = n_side * a;
    box.height = n_side * a * std::sqrt(3.0) / 2.0;
    std::mt19937_64 gen(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int iy = 0; iy < n_side; ++iy)
      for (int ix = 0; ix < n_side; ++ix) {
        const int i = iy * n_side + ix;
        s.x[i] = (ix + 0.25 + 0.5 * (iy % 2)) * a;
        s.y[i] = (iy + 0.5) * a * std::sqrt(3.0) / 2.0;
        s.radius[i] = 0.5, s.mass[i] = 1.0, s.inv_mass[i] = 1.0;
        s.vx[i] = u(gen), s.vy[i] = u(gen);
      }
    s.vx -= s.vx.mean();
    s.vy -= s.vy.mean();
    const double ke = 0.5 * (s.vx.square() + s.vy.square()).sum();
    s.vx *= std::sqrt(1e-5 * s.n_free / ke);
    s.vy *= std::sqrt(1e-5 * s.n_free / ke);
    e_vib = 1e-5 * s.n_free;
    WorldSettings ws;
    ws.law = ContactLaw{1.0, 0.0, false};
    const double t_col = granular::smallest_pair_collision_time(s, ws.law);
    ws.dt = t_col / (k == 0 ? 50.0 : 100.0);
    World w(s, box, ws);
    ASSERT_EQ(w.contacts().size(), 3u * s.n_free);
    const double e0 = w.ledger().total();
    max_err[k] = 0.0;
    while (w.time() < 100.0 * t_col) {
      w.step();
      max_err[k] = std::max(max_err[k], std::abs(w.ledger().total() - e0));
    }
    EXPECT_EQ(w.contacts().size(), 3u * s.n_free) << "a contact opened: the test's premise fails";
    const double omega_dt = 3.0 * ws.dt;
    EXPECT_LE(max_err[k], omega_dt * omega_dt / 4.0 * e_vib) << "dt = t_col / " << (k == 0 ? 50 : 100);
    std::printf("[energy] lattice, dt = t_col/%d: max |E-E0| / E_vib = %.3e (bound %.3e)\n", k == 0 ? 50 : 100,
                max_err[k] / e_vib, omega_dt * omega_dt / 4.0);
  }
  std::printf("[energy] lattice error ratio dt/(dt/2) = %.3f\n", max_err[0] / max_err[1]);
  EXPECT_GT(max_err[0] / max_err[1], 3.5);
  EXPECT_LT(max_err[0] / max_err[1], 4.5);
}

double total_momentum(const State& s, bool y) {
  double p = 0.0;
  for (int i = 0; i < s.n_free; ++i) p += s.mass[i] * (y ? s.vy[i] : s.vx[i]);
  return p;
}

// Momentum in a fully periodic box with a dashpot and the clamp, for every
// damping scheme. Each step adds sum_i m_i (f_i / m_i) dt, which is zero up to
// round-off of the pairwise sums: about 1e-16 of sum_i m_i |v_i| per step,
// growing at most like the square root of the step count (4e4 steps: ~2e-14;
// allowed 1e-12).
TEST(Conservation, MomentumExactInPeriodicBox) {
  for (DampingVelocity d : {DampingVelocity::HalfStep, DampingVelocity::Predicted, DampingVelocity::Corrected}) {
    for (bool clamp : {false, true}) {
      Box box;
      State s = dense_periodic_packing(7, 0.84, 0.05, 3, box);
      WorldSettings ws;
      ws.law = ContactLaw{1.0, 1.0, clamp};
      ws.dt = granular::smallest_pair_collision_time(s, ws.law) / 50.0;
      ws.damping = d;
      World w(s, box, ws);
      const double px0 = total_momentum(w.state(), false), py0 = total_momentum(w.state(), true);
      double scale = 0.0;
      for (int i = 0; i < s.n_free; ++i) scale += s.mass[i] * std::hypot(s.vx[i], s.vy[i]);
      double worst = 0.0;
      for (int n = 0; n < 40000; ++n) {
        w.step();
        worst = std::max({worst, std::abs(total_momentum(w.state(), false) - px0),
                          std::abs(total_momentum(w.state(), true) - py0)});
      }
      SCOPED_TRACE(std::string(clamp ? "clamp " : "no clamp ") + granular::to_string(d));
      std::printf("[momentum] %-9s %-8s max |P - P0| / sum m|v| = %.2e (P0 = %.4g, %.4g; kinetic energy "
                  "left %.2e of the start)\n",
                  granular::to_string(d), clamp ? "clamp" : "no clamp", worst / scale, px0, py0,
                  w.kinetic_energy() / (0.05 * s.n_free));
      EXPECT_LE(worst, 1e-12 * scale);
      EXPECT_GT(std::abs(px0) + std::abs(py0), 1e-3 * scale) << "the test needs a nonzero momentum";
      // Energy was dissipated (the dashpot acted) while the momentum stayed.
      EXPECT_LT(w.kinetic_energy(), 0.5 * 0.05 * s.n_free);
    }
  }
}

// Newton's third law pair by pair: each Contact of World::contacts(), recomputed
// with i and j swapped, has the opposite normal and branch and the same force
// magnitude, so the force on j is minus the force on i; the forces the kernel
// accumulated in the state are the sums of the Contact forces; and all forces,
// walls included, add up to zero.
TEST(Conservation, ThirdLawPairByPair) {
  for (bool clamp : {false, true}) {
    for (bool periodic : {true, false}) {
      Box box;
      State s = dense_periodic_packing(7, 0.86, 0.05, 17, box);
      if (!periodic) {
        // The same grains between two rough walls: squeeze the rows onto the
        // packing so that grains touch the walls.
        box.periodic_y = false;
        box.y_bottom = 0.0;
        box.y_top = box.height;
        for (int i = 0; i < s.n_free; ++i) s.y[i] = 0.25 + s.y[i] * (box.height - 0.5) / box.height;
        granular::append_wall_rows(s, box, 1.0, 1.0);
      }
      const ContactLaw law{1.0, 1.3, clamp};
      WorldSettings ws;
      ws.law = law;
      // A new World holds the forces at t = 0, computed with the velocities the
      // state has, as World::contacts() recomputes them.
      const World w(s, box, ws);
      s = w.state();
      const auto contacts = w.contacts();
      ASSERT_GT(contacts.size(), 50u);
      Eigen::ArrayXd fx = Eigen::ArrayXd::Zero(s.size()), fy = Eigen::ArrayXd::Zero(s.size());
      int wall_contacts = 0, attractive = 0;
      for (const auto& c : contacts) {
        ASSERT_LT(c.i, c.j);
        ASSERT_LT(c.i, s.n_free);
        wall_contacts += c.j >= s.n_free;
        attractive += c.force < 0.0;
        // Swapped: j seen from i.
        double dx = granular::minimum_image(s.x[c.j] - s.x[c.i], box.width);
        double dy = s.y[c.j] - s.y[c.i];
        if (box.periodic_y) dy = granular::minimum_image(dy, box.height);
        const double r = std::hypot(dx, dy);
        const double nx = dx / r, ny = dy / r;
        const double vn = (s.vx[c.j] - s.vx[c.i]) * nx + (s.vy[c.j] - s.vy[c.i]) * ny;
        const double overlap = s.radius[c.i] + s.radius[c.j] - r;
        const double f = law.normal_force(overlap, vn, law.reduced_mass(s.mass[c.j], s.mass[c.i]));
        EXPECT_NEAR(dx, -c.branch_x, 1e-12);
        EXPECT_NEAR(dy, -c.branch_y, 1e-12);
        EXPECT_NEAR(nx, -c.nx, 1e-12);
        EXPECT_NEAR(ny, -c.ny, 1e-12);
        EXPECT_NEAR(overlap, c.overlap, 1e-12);
        EXPECT_NEAR(f, c.force, 1e-12 * (1.0 + std::abs(f)));
        // The force on j is -force on i.
        fx[c.i] += c.force * c.nx, fy[c.i] += c.force * c.ny;
        fx[c.j] += f * nx, fy[c.j] += f * ny;
      }
      SCOPED_TRACE(std::string(clamp ? "clamp" : "no clamp") + (periodic ? " periodic" : " walls"));
      if (!periodic) {
        EXPECT_GT(wall_contacts, 0);
      }
      if (clamp) {
        EXPECT_EQ(attractive, 0);
      } else {
        EXPECT_GT(attractive, 0) << "the test needs some attractive (dashpot-dominated) contacts";
      }
      double sum_x = 0.0, sum_y = 0.0, scale = 0.0;
      for (int i = 0; i < s.size(); ++i) {
        EXPECT_NEAR(s.fx[i], fx[i], 1e-12) << "particle " << i;
        EXPECT_NEAR(s.fy[i], fy[i], 1e-12) << "particle " << i;
        sum_x += s.fx[i], sum_y += s.fy[i], scale += std::hypot(s.fx[i], s.fy[i]);
      }
      EXPECT_LE(std::abs(sum_x), 1e-14 * scale);
      EXPECT_LE(std::abs(sum_y), 1e-14 * scale);
    }
  }
}

}  // namespace
