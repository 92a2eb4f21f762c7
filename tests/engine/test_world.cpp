// The world's poke spring (World::set_poke): what the GUI's lesson uses to show
// a packing answering a pull.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/presets.hpp"
#include "granular/world.hpp"

namespace {

using namespace granular;

void run(Experiment& e) {
  while (!e.done()) e.advance(1 << 20);
}

}  // namespace

// A grain pulled by the poke spring: the force on it is k |X - x|, it moves
// towards X, and the energy ledger books the spring so its residual stays the
// integrator's error through grabbing, dragging and letting go.
TEST(Poke, PullsAGrainAndTheLedgerBooksIt) {
  Experiment e(load_preset("seed", {"protocol.nu_start=0.86", "protocol.nu_end=0.86"}));
  run(e);
  World& w = e.world();
  const int g = 40;
  const double x0 = w.state().x[g], y0 = w.state().y[g];
  const double scale = std::abs(w.ledger().external_work) + w.ledger().total();
  const double before = w.ledger().residual();
  Poke p{g, x0 + 0.5, y0, 0.05};
  e.set_poke(p);
  EXPECT_NEAR(w.poke_force(), 0.05 * 0.5, 1e-12);
  EXPECT_NEAR(w.ledger().external_work - e.rows().back().external_work, 0.5 * 0.05 * 0.25, 1e-12);
  for (int k = 0; k < 3000; ++k) w.step();
  EXPECT_GT(w.state().x[g] - x0, 0.01) << "the grain did not follow the pull";
  p.x += 0.3;  // drag
  e.set_poke(p);
  for (int k = 0; k < 3000; ++k) w.step();
  e.set_poke({});  // let go
  EXPECT_EQ(w.poke_force(), 0.0);
  for (int k = 0; k < 3000; ++k) w.step();
  const double drift = std::abs(w.ledger().residual() - before);
  std::printf("[poke] grain moved %.3g; ledger residual changed by %.3g (scale %.3g)\n", w.state().x[g] - x0, drift,
              scale);
  EXPECT_LT(drift, 1e-3 * scale);
  // Only free grains, finite values.
  EXPECT_THROW(e.set_poke(Poke{w.state().n_free + 1, 0, 0, 1}), Error);
  EXPECT_THROW(e.set_poke(Poke{g, NAN, 0, 1}), Error);
}

// The bounded poke (#30 item 7: a fast drag pulled a grain straight through a
// rigid packing, its spring's force growing with the drag): past a stretch of
// max_force / k the force stays max_force, and its energy is booked so that the
// ledger still closes. With the same far pull, a grain of the seed's packing at
// nu = 0.88 (rigid) barely moves; one at 0.80 (loose, below nu_c) goes far.
TEST(Poke, BoundedForceResistedByARigidPackingOnly) {
  auto moved = [](double nu, double* drift_out) {
    Experiment e(load_preset("seed", {"protocol.nu_start=" + std::to_string(nu), "protocol.nu_end=" +
                                                                                  std::to_string(nu)}));
    run(e);
    World& w = e.world();
    const int g = 40;
    const double x0 = w.state().x[g], y0 = w.state().y[g];
    const double before = w.ledger().residual();
    const Poke p{g, x0 + 5.0, y0, 0.1, 0.01};  // five diameters away: far past the bound's 0.1
    e.set_poke(p);
    EXPECT_NEAR(w.poke_force(), 0.01, 1e-12);
    const double work = w.ledger().external_work - e.rows().back().external_work;
    EXPECT_NEAR(work, 0.5 * 0.01 * 0.1 + 0.01 * 4.9, 1e-12);
    const double scale = work + std::abs(w.ledger().total());
    double dx = 0, x = x0;  // unwrapped across the periodic seam
    for (int k = 0; k < 4000; ++k) {
      w.step();
      const double step = w.state().x[g] - x;
      dx += step - w.box().width * std::round(step / w.box().width);
      x = w.state().x[g];
    }
    EXPECT_LE(w.poke_force(), 0.01 + 1e-15);
    e.set_poke({});
    for (int k = 0; k < 2000; ++k) w.step();
    *drift_out = std::abs(w.ledger().residual() - before) / scale;
    return dx;
  };
  double drift_rigid = 0, drift_loose = 0;
  const double rigid = moved(0.88, &drift_rigid), loose = moved(0.80, &drift_loose);
  std::printf("[poke] pulled by at most 0.01 k_n x0: moved %.3g x0 at nu = 0.88, %.3g x0 at 0.80; ledger drift %.2g, "
              "%.2g of its scale\n", rigid, loose, drift_rigid, drift_loose);
  EXPECT_LT(std::abs(rigid), 0.1);
  EXPECT_GT(loose, 1.0);
  EXPECT_LT(drift_rigid, 1e-3);
  // The loose grain strikes others at speed: the integrator's error is larger
  // there, as large with an unbounded spring of the same starting force (0.3 %).
  EXPECT_LT(drift_loose, 1e-2);
  Experiment e(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.80"}));
  EXPECT_THROW(e.set_poke(Poke{0, 0, 0, 1, 0}), Error);  // a bound > 0
}
