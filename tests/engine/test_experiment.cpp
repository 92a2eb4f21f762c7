// The experiment's sweep turned and extended (Experiment::reverse, extend): what
// the GUI's lesson uses to show rigidity lost, and the direction a checkpoint keeps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "granular/checkpoint.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/nu_c.hpp"
#include "granular/presets.hpp"

namespace {

using namespace granular;

void run(Experiment& e) {
  while (!e.done()) e.advance(1 << 20);
}

}  // namespace

// Compress to 0.88, then decompress to nu_start: every state at rest, on the
// same grid, direction -1, rigidity lost again on the way down; nu_c reads the
// compression branch only.
TEST(Unjamming, DecompressionRecordsTheWayBackDown) {
  Experiment e(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.88"}));
  run(e);
  const std::vector<Measurement> up = e.rows();
  ASSERT_EQ(up.size(), 9u);
  e.reverse();
  EXPECT_EQ(e.direction(), -1);
  EXPECT_FALSE(e.done());
  run(e);
  const std::vector<Measurement>& all = e.rows();
  ASSERT_EQ(all.size(), 9u + 8u);  // 0.87 down to 0.80
  for (std::size_t i = up.size(); i < all.size(); ++i) {
    const Measurement& m = all[i];
    EXPECT_EQ(m.direction, -1);
    EXPECT_EQ(m.at_rest, 1);
    EXPECT_NEAR(m.nu, 0.88 - 0.01 * static_cast<double>(i - up.size() + 1), 1e-12) << i;
  }
  EXPECT_TRUE(rigid_backbone(all[up.size()])) << "just below 0.88 it is still jammed";
  EXPECT_FALSE(rigid_backbone(all.back())) << "at 0.80 the packing has unjammed";
  const NuCEstimate both = estimate_nu_c(all), compression = estimate_nu_c(up);
  EXPECT_EQ(both.summary, compression.summary);
  // At the bottom the sweep can turn and compress again.
  EXPECT_TRUE(e.done());
  e.reverse();
  EXPECT_EQ(e.direction(), 1);
  EXPECT_FALSE(e.done());
  // A packing still on its way to nu_start, or at nu_start itself, has nothing to
  // decompress: refused with the reason, and the direction stays.
  Experiment fresh(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.88"}));
  EXPECT_THROW(fresh.reverse(), Error);
  Experiment one(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.80"}));
  run(one);
  try {
    one.reverse();
    ADD_FAILURE() << "decompressed below nu_start";
  } catch (const Error& x) {
    EXPECT_NE(std::string(x.what()).find("protocol.nu_start"), std::string::npos) << x.what();
  }
  EXPECT_EQ(one.direction(), 1);
  EXPECT_TRUE(one.done());
}

TEST(Unjamming, AFinishedSweepCanBeExtended) {
  Experiment e(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.81"}));
  run(e);
  ASSERT_EQ(e.rows().size(), 2u);
  e.extend(0.83);
  EXPECT_FALSE(e.done());
  run(e);
  ASSERT_EQ(e.rows().size(), 4u);
  EXPECT_NEAR(e.rows().back().nu, 0.83, 1e-12);
  EXPECT_EQ(e.settings().protocol.nu_end, 0.83);
  EXPECT_THROW(e.extend(1.5), Error);
  EXPECT_THROW(e.extend(0.7), Error);  // below nu_start: validate() refuses it
}

TEST(Unjamming, DirectionIsInTheCheckpoint) {
  Experiment e(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.84"}));
  run(e);
  e.reverse();
  e.advance(500);
  const auto resumed = resume(parse_checkpoint(serialize_checkpoint(make_checkpoint(e, OutputSettings{})), "mem"));
  EXPECT_EQ(resumed->direction(), -1);
  run(e);
  run(*resumed);
  ASSERT_EQ(resumed->rows().size(), e.rows().size());
  EXPECT_EQ(resumed->rows().back().nu, e.rows().back().nu);
  EXPECT_EQ(resumed->rows().back().potential, e.rows().back().potential);
}

// A live change refused says first what was changed (#30 item 14: gamma_n = 100
// was refused in six lines that began with "time.dt = ... cannot be stable"):
// the dashpot's bound at the running step, in a few lines; a refused dt still
// names dt; the old values stay.
TEST(LiveChange, ARefusalLeadsWithTheKeyChanged) {
  Experiment e(load_preset("seed", {"protocol.nu_start=0.80", "protocol.nu_end=0.80"}));
  e.set_parameter("time.dt", 0.005);
  const double gamma = e.settings().contact.gamma_n;
  try {
    e.set_parameter("contact.gamma_n", 100.0);
    ADD_FAILURE() << "gamma_n = 100 accepted at dt = 0.005";
  } catch (const Error& x) {
    const std::string m = x.what();
    EXPECT_EQ(m.rfind("contact.gamma_n = 100 ", 0), 0u) << m;
    EXPECT_NE(m.find("time.dt = 0.005"), std::string::npos) << m;
    EXPECT_NE(m.find("contact.gamma_n <= "), std::string::npos) << m;
    EXPECT_LT(m.size(), 220u) << m;
  }
  EXPECT_EQ(e.settings().contact.gamma_n, gamma);
  try {
    e.set_parameter("time.dt", 5.0);
    ADD_FAILURE() << "dt = 5 accepted";
  } catch (const Error& x) {
    EXPECT_EQ(std::string(x.what()).rfind("time.dt = 5", 0), 0u) << x.what();
  }
  EXPECT_EQ(e.settings().time.dt, 0.005);
}
