// Rough walls through the seed's whole sweep, and the wall pressure at rest.
//
//  - Containment: after every slice of a seed sweep (nu 0.45 placement, approach,
//    0.75 to 0.90), every free grain lies strictly between the wall rows' centre
//    lines; the bottom row never moves; the top row moves only down, all of it
//    together, with the box's y_top; wall particles keep velocity 0.
//  - Pressure: at rest the force per length on the top wall equals the virial
//    sigma_yy (the virial area is between the wall rows' centre lines, where the
//    branch vectors of free-wall contacts end), and equals the bottom wall's. A
//    finite relaxation threshold leaves a kinetic residue that breaks the balance;
//    the agreement must improve when the threshold is lowered.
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

struct Agreement {
  double worst_rel_virial = 0.0, worst_rel_walls = 0.0, worst_abs = 0.0;  // over all loaded rows
  double worst_rel_well_loaded = 0.0;  // rows loaded far above the residue (P > 10 bound)
  int rows = 0, well_loaded = 0;
};

// The residue a kinetic energy eps per grain can leave. At rest the wall load
// balances sigma_yy exactly; a vibration of energy eps per grain has force
// amplitudes ~ sqrt(2 k_n eps) per grain, and their moments add up at random over
// N grains across the height H, so the wall pressure and sigma_yy (areas W H) can
// differ by about sqrt(N) sqrt(2 k_n eps) H / (W H). Allowed: four times that.
double residue_bound(double eps, int n, double width) { return 4.0 * std::sqrt(2.0 * 1.0 * eps * n) / width; }

Agreement agreement(const std::vector<Measurement>& rows, long long from_grid_index, double eps, int n, double width) {
  Agreement a;
  const double bound = residue_bound(eps, n, width);
  for (const Measurement& m : rows) {
    if (m.grid_index < from_grid_index || m.pressure_top <= 0.0) continue;
    ++a.rows;
    const double d_virial = std::abs(m.pressure_top - m.stress_yy);
    const double d_walls = std::abs(m.pressure_top - m.pressure_bottom);
    a.worst_rel_virial = std::max(a.worst_rel_virial, d_virial / m.pressure_top);
    a.worst_rel_walls = std::max(a.worst_rel_walls, d_walls / m.pressure_top);
    a.worst_abs = std::max({a.worst_abs, d_virial, d_walls});
    if (m.pressure_top > 10.0 * bound) {
      ++a.well_loaded;
      a.worst_rel_well_loaded = std::max({a.worst_rel_well_loaded, d_virial / m.pressure_top, d_walls / m.pressure_top});
    }
    EXPECT_LE(d_virial, bound) << "nu " << m.nu << " threshold " << eps;
    EXPECT_LE(d_walls, bound) << "nu " << m.nu << " threshold " << eps;
  }
  return a;
}

// The seed preset to nu_end = 0.88, once with the seed's threshold 1e-6 and once
// with 1e-10 from the grid index 9 (nu = 0.84, where the seed packing has jammed
// and carries a load) on: below jamming the free grains lose energy only in rare
// collisions, and 1e-10 would take millions of steps there.
TEST(WallPressure, EqualsVirialStressAtRest) {
  const long long jammed_from = 9;
  std::vector<Measurement> loose, tight;
  int n = 0;
  double width = 0.0;
  {
    Experiment e(granular::load_preset("seed", {"protocol.nu_end=0.88"}));
    while (!e.done()) e.advance(100000);
    loose = e.rows();
    n = e.world().state().n_free;
    width = e.world().box().width;
  }
  {
    Experiment e(granular::load_preset("seed", {"protocol.nu_end=0.88"}));
    bool switched = false;
    while (!e.done()) {
      e.advance(1000);
      if (!switched && e.protocol_state().grid_index >= jammed_from) {
        e.set_relaxation_threshold(1e-10);
        switched = true;
      }
    }
    tight = e.rows();
  }
  ASSERT_EQ(loose.size(), 14u);
  ASSERT_EQ(tight.size(), 14u);
  for (const Measurement& m : tight)
    if (m.grid_index >= jammed_from) {
      EXPECT_LE(m.kinetic / n, 1e-10);
    }
  const Agreement a = agreement(loose, jammed_from, 1e-6, n, width);
  const Agreement b = agreement(tight, jammed_from, 1e-10, n, width);
  std::printf("[pressure] threshold 1e-6: %d loaded rows, worst |P_top - sigma_yy| / P_top %.2e, |P_top - P_bottom| "
              "/ P_top %.2e (abs %.2e, bound %.2e)\n",
              a.rows, a.worst_rel_virial, a.worst_rel_walls, a.worst_abs, residue_bound(1e-6, n, width));
  std::printf("[pressure] threshold 1e-10: %d loaded rows, worst |P_top - sigma_yy| / P_top %.2e, |P_top - P_bottom| "
              "/ P_top %.2e (abs %.2e, bound %.2e); %d rows with P > 10 bound: worst relative %.2e\n",
              b.rows, b.worst_rel_virial, b.worst_rel_walls, b.worst_abs, residue_bound(1e-10, n, width),
              b.well_loaded, b.worst_rel_well_loaded);
  for (const Measurement& m : tight)
    if (m.grid_index >= jammed_from)
      std::printf("[pressure]   nu %.2f: P_top %.6e  P_bottom %.6e  sigma_yy %.6e\n", m.nu, m.pressure_top,
                  m.pressure_bottom, m.stress_yy);
  ASSERT_GE(a.rows, 4);
  ASSERT_GE(b.rows, 4);
  // Relative agreement where the load is well above the residue scale (at 1e-10,
  // P > 5.7e-4: measured worst 6e-4 relative, over 4 rows). The barely jammed
  // state at nu = 0.84 (P = 2e-4) meets only the absolute bound: there the
  // wall-wall difference, the net force on the grains, i.e. the packing's softest
  // (centre-of-mass) mode, is 1e-2 of P.
  EXPECT_GE(b.well_loaded, 3);
  EXPECT_LT(b.worst_rel_well_loaded, 5e-3);
  // A threshold 10^4 times lower in energy (100 times in force amplitude, by the
  // estimate above) must gain at least ten, relative and absolute, over all
  // loaded rows.
  EXPECT_LT(b.worst_rel_virial, a.worst_rel_virial / 10.0);
  EXPECT_LT(b.worst_abs, a.worst_abs / 10.0);
}

}  // namespace
