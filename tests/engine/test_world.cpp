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
