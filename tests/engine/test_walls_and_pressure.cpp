// Rough walls through the seed's whole sweep, and the wall pressure at rest.
//
//  - Containment: after every slice of a seed sweep (nu 0.45 placement, approach,
//    0.75 to 0.90), every free grain lies strictly between the wall rows' centre
//    lines; the bottom row never moves; the top row moves only down, all of it
//    together, with the box's y_top; wall particles keep velocity 0.
//  - Pressure: at rest the force per length on the top wall equals the virial
//    sigma_yy (the virial area is between the wall rows' centre lines, where the
//    branch vectors of free-wall contacts end), and equals the bottom wall's. A
//    kinetic threshold alone leaves the packing moving, which breaks the balance;
//    the rest certificate holds it to its tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/presets.hpp"

namespace {

using granular::Experiment;
using granular::GrainKind;
using granular::Measurement;
using granular::State;

TEST(Walls, ContainEveryGrainThroughTheSeedSweep) {
  Experiment e(granular::load_preset("seed"));
  const State s0 = e.world().state();
  const int n_free = s0.n_free;
  ASSERT_EQ(n_free, 100);
  int n_bottom = 0, n_top = 0;
  for (int i = n_free; i < s0.size(); ++i) {
    n_bottom += s0.kind[i] == GrainKind::Bottom;
    n_top += s0.kind[i] == GrainKind::Top;
  }
  ASSERT_EQ(n_bottom, 10);
  ASSERT_EQ(n_top, 10);
  double top_prev = e.world().box().y_top;
  long long slices = 0, top_moves = 0;
  double min_clearance = INFINITY;  // smallest distance of a free centre to a wall row
  while (!e.done()) {
    e.advance(1000);
    ++slices;
    const State& s = e.world().state();
    const granular::Box& box = e.world().box();
    ASSERT_EQ(s.size(), s0.size());
    for (int i = 0; i < n_free; ++i) {
      ASSERT_GT(s.y[i], box.y_bottom) << "grain " << i << " below the bottom wall at step " << e.world().steps();
      ASSERT_LT(s.y[i], box.y_top) << "grain " << i << " above the top wall at step " << e.world().steps();
      min_clearance = std::min({min_clearance, s.y[i] - box.y_bottom, box.y_top - s.y[i]});
    }
    for (int i = n_free; i < s.size(); ++i) {
      ASSERT_EQ(s.kind[i], s0.kind[i]);
      ASSERT_EQ(s.x[i], s0.x[i]) << "wall particle " << i << " moved sideways";
      ASSERT_EQ(s.vx[i], 0.0);
      ASSERT_EQ(s.vy[i], 0.0);
      if (s.kind[i] == GrainKind::Bottom) {
        ASSERT_EQ(s.y[i], s0.y[i]) << "the bottom wall moved";
        ASSERT_EQ(s.y[i], box.y_bottom);
      } else {
        ASSERT_EQ(s.y[i], box.y_top) << "the top row is not at the box's y_top";
      }
    }
    ASSERT_LE(box.y_top, top_prev) << "the top wall moved up";
    top_moves += box.y_top < top_prev;
    top_prev = box.y_top;
  }
  std::printf("[walls] %lld slices, top wall moved down in %lld of them, to %.6f; closest centre to a wall row %.4f\n",
              slices, top_moves, top_prev, min_clearance);
  EXPECT_EQ(e.rows().size(), 16u);
  EXPECT_GT(top_moves, 15);
  EXPECT_LT(top_prev, s0.y[s0.size() - 1]);
}

// The seed preset to nu_end = 0.88, three ways: the seed's literal protocol (the
// kinetic threshold alone), certified at the default force tolerance, and
// certified at 1e-5. At rest the wall load balances sigma_yy exactly (both are the
// springs' forces and sigma_yy's area is between the wall rows' centre lines,
// observables.hpp), so their difference is the certificate's residual.
TEST(WallPressure, EqualsVirialStressAtRest) {
  const long long jammed_from = 9;  // nu = 0.84: the seed packing carries a load from about here
  auto run = [](const std::vector<std::string>& extra) {
    std::vector<std::string> o = {"protocol.nu_end=0.88"};
    o.insert(o.end(), extra.begin(), extra.end());
    Experiment e(granular::load_preset("seed", o));
    while (!e.done()) e.advance(100000);
    return e.rows();
  };
  const auto literal = run({"protocol.relaxation=dashpot", "protocol.rest=kinetic"});
  const auto certified = run({});
  const auto tight = run({"protocol.force_tolerance=1e-5"});
  ASSERT_EQ(literal.size(), 14u);
  ASSERT_EQ(certified.size(), 14u);
  ASSERT_EQ(tight.size(), 14u);
  struct Worst {
    double virial = 0.0, walls = 0.0;
    int rows = 0;
  };
  auto worst = [&](const std::vector<Measurement>& rows, const char* name) {
    Worst w;
    for (const Measurement& m : rows) {
      const double p = 0.5 * (m.pressure_top + m.pressure_bottom);
      if (m.grid_index < jammed_from || p <= 1e-4) continue;  // the fit's floor: loaded states
      ++w.rows;
      w.virial = std::max(w.virial, std::abs(p - m.stress_yy) / p);
      w.walls = std::max(w.walls, std::abs(m.pressure_top - m.pressure_bottom) / p);
    }
    std::printf("[pressure] %-22s %d loaded rows: worst |P - sigma_yy| / P %.2e, |P_top - P_bottom| / P %.2e\n",
                name, w.rows, w.virial, w.walls);
    return w;
  };
  const Worst a = worst(literal, "seed's kinetic rest");
  const Worst b = worst(certified, "certified (1e-3)");
  const Worst c = worst(tight, "certified (1e-5)");
  ASSERT_GE(b.rows, 4);
  ASSERT_GE(c.rows, 4);
  // At rest: equal to 1e-3 (docs/physics.md), and the walls to the tolerance the
  // certificate holds them to.
  EXPECT_LT(b.virial, 1e-3);
  EXPECT_LE(b.walls, 1e-3 * (1 + 1e-9));
  EXPECT_LT(c.virial, 1e-5 * 20);
  EXPECT_LE(c.walls, 1e-5 * (1 + 1e-9));
  // The kinetic threshold alone leaves the packing moving: far worse.
  EXPECT_GT(a.walls, 10.0 * b.walls);
  for (const Measurement& m : certified) EXPECT_EQ(m.at_rest, 1);
}

}  // namespace
