// Determinism: the same scene gives the same bits. The build has no FMA
// contraction and no -march=native (CMakeLists.txt), the radii come from a fully
// specified generator, and the force sums run in an order fixed by sorted
// neighbour lists, so a trajectory is a pure function of the settings.
//
// The stored hash pins the seed preset's trajectory after 20000 steps. It must be
// updated (and the change explained) whenever a commit changes the trajectory on
// purpose: the integrator, the force kernel's summation order, the placement, the
// radii or the protocol's early steps. An unintended change of any of these
// fails here first.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/experiment.hpp"
#include "granular/presets.hpp"

namespace {

using granular::Experiment;
using granular::Measurement;
using granular::State;

// FNV-1a, 64 bits, over the bytes of x, y, vx, vy of every particle (walls too).
std::uint64_t fnv1a64(const State& s) {
  std::uint64_t h = 14695981039346656037ull;
  auto feed = [&](const Eigen::ArrayXd& a) {
    const auto* p = reinterpret_cast<const unsigned char*>(a.data());
    for (std::size_t k = 0; k < static_cast<std::size_t>(a.size()) * sizeof(double); ++k) {
      h ^= p[k];
      h *= 1099511628211ull;
    }
  };
  feed(s.x);
  feed(s.y);
  feed(s.vx);
  feed(s.vy);
  return h;
}

std::uint64_t seed_hash_after(long long steps, long long slice) {
  Experiment e(granular::load_preset("seed"));
  while (e.world().steps() < steps) e.advance(std::min(slice, steps - e.world().steps()));
  EXPECT_EQ(e.world().steps(), steps);
  return fnv1a64(e.world().state());
}

// The value printed by this test's first run, confirmed by a second run in a
// separate process. Last changed when the approach to nu_start stopped waiting
// while no two grains touch (after the seed preset's relaxation became
// "dashpot-fire" with a certified rest).
constexpr std::uint64_t kSeedHash20000 = 0xde79b44652ae60eaull;

TEST(Determinism, SeedPresetStateHash) {
  const std::uint64_t a = seed_hash_after(20000, 20000);
  const std::uint64_t b = seed_hash_after(20000, 20000);
  std::printf("[determinism] seed preset after 20000 steps: FNV-1a-64 = 0x%016llx\n",
              static_cast<unsigned long long>(a));
  EXPECT_EQ(a, b) << "two runs in one process differ";
  EXPECT_EQ(a, kSeedHash20000) << "the seed trajectory changed; if on purpose, update kSeedHash20000";
}

// Driving the experiment in slices of any size changes nothing: the protocol's
// decisions are taken per step, not per slice.
TEST(Determinism, SliceSizeDoesNotMatter) {
  EXPECT_EQ(seed_hash_after(20000, 20000), seed_hash_after(20000, 7));
  EXPECT_EQ(seed_hash_after(20000, 20000), seed_hash_after(20000, 1000));
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Two experiments from the same settings: identical rows, field by field and bit
// by bit, through a whole seed sweep.
TEST(Determinism, TwoExperimentsSameRows) {
  const granular::Settings settings = granular::load_preset("seed");
  Experiment a(settings), b(settings);
  while (!a.done()) a.advance(50000);
  while (!b.done()) b.advance(33333);  // another slicing, too
  ASSERT_EQ(a.rows().size(), b.rows().size());
  ASSERT_EQ(a.rows().size(), 16u);
  for (std::size_t k = 0; k < a.rows().size(); ++k) {
    const Measurement& p = a.rows()[k];
    const Measurement& q = b.rows()[k];
    SCOPED_TRACE("row " + std::to_string(k));
    EXPECT_EQ(p.index, q.index);
    EXPECT_EQ(p.grid_index, q.grid_index);
    EXPECT_EQ(p.step, q.step);
    EXPECT_EQ(p.relax_steps, q.relax_steps);
    EXPECT_EQ(p.contacts, q.contacts);
    EXPECT_EQ(p.wall_contacts, q.wall_contacts);
    EXPECT_EQ(p.rattlers, q.rattlers);
    for (auto [x, y] : {std::pair{p.time, q.time}, {p.nu, q.nu}, {p.nu_bulk, q.nu_bulk}, {p.height, q.height},
                        {p.z, q.z}, {p.z_rattler_free, q.z_rattler_free}, {p.potential, q.potential},
                        {p.kinetic, q.kinetic}, {p.pressure_top, q.pressure_top},
                        {p.pressure_bottom, q.pressure_bottom}, {p.pressure_virial, q.pressure_virial},
                        {p.stress_yy, q.stress_yy}, {p.external_work, q.external_work},
                        {p.dissipated, q.dissipated}, {p.ledger_residual, q.ledger_residual}})
      EXPECT_TRUE(same_bits(x, y)) << x << " vs " << y;
  }
  EXPECT_EQ(fnv1a64(a.world().state()), fnv1a64(b.world().state()));
}

}  // namespace

// The sweep ends at the last grid point at or below nu_end, never past it (it used
// to record the nearest one: nu_end = 0.896 recorded 0.90), and a nu_end on the
// grid is still recorded although nu_start + k step rounds above it.
TEST(Sweep, LastStateIsTheLastGridPointAtOrBelowNuEnd) {
  for (const auto& [nu_end, last_k] : {std::pair{0.896, 3LL}, std::pair{0.89, 3LL}, std::pair{0.8999, 3LL},
                                       std::pair{0.9, 4LL}}) {
    Experiment e(granular::load_preset(
        "seed", {"protocol.nu_start=0.86", "protocol.nu_end=" + std::to_string(nu_end), "protocol.rest=kinetic"}));
    while (!e.done()) e.advance(100000);
    ASSERT_FALSE(e.rows().empty());
    EXPECT_EQ(e.rows().back().grid_index, last_k) << "nu_end = " << nu_end;
    EXPECT_LE(0.86 + 0.01 * static_cast<double>(e.rows().back().grid_index), nu_end + 1e-12);
  }
}

// A starting configuration denser than nu_start: the sweep begins on the first grid
// point at or above it and says so; one past nu_end is refused, not recorded.
TEST(Sweep, DenseStartingConfigurationIsNamed) {
  Experiment full(granular::load_preset("seed", {"protocol.rest=kinetic"}));
  while (!full.done()) full.advance(100000);
  const std::string path = ::testing::TempDir() + "granular_dense_start.csv";
  granular::write_configuration(path, full.world().state());  // at nu = 0.90, grid point 15
  Experiment e(granular::load_preset("seed", {"grains.initial_configuration=" + path, "protocol.rest=kinetic"}));
  ASSERT_EQ(e.warnings().size(), 1u);
  EXPECT_NE(e.warnings()[0].find("denser than protocol.nu_start = 0.75: the sweep begins at nu = 0.9"),
            std::string::npos)
      << e.warnings()[0];
  while (!e.done()) e.advance(100000);
  ASSERT_EQ(e.rows().size(), 1u);
  EXPECT_EQ(e.rows()[0].grid_index, 15);
  try {
    Experiment past(granular::load_preset("seed", {"grains.initial_configuration=" + path, "protocol.nu_end=0.85"}));
    ADD_FAILURE() << "a sweep that starts past nu_end was accepted";
  } catch (const granular::Error& err) {
    EXPECT_EQ(err.kind(), granular::ErrorKind::Scene);
    EXPECT_NE(std::string(err.what()).find("above protocol.nu_end = 0.85: nothing to sweep"), std::string::npos)
        << err.what();
  }
  std::remove(path.c_str());
}
