// The Verlet list (cell list plus skin) against brute force O(N^2) with the
// minimum image, on 50 random dense configurations: rough walls and fully
// periodic boxes, radii from draw_radii, grains placed exactly on cell edges, at
// x = 0 and just below W (and at y = 0, just below H when periodic), box widths
// that give 1, 2 and many cells per period.
//
// Checked: the list holds exactly the pairs closer than R_i + R_j + skin with at
// least one free grain (so every touching pair, and no wall-wall pair), partners
// sorted and unique; find_contacts returns exactly the brute-force touching pairs
// with their overlaps and normals; after random moves shorter than skin/2 the list
// is still valid (needs_rebuild false) and still holds every touching pair, also
// for grains that moved across the seam; a move longer than skin/2 needs a rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "forces.hpp"
#include "neighbour_list.hpp"
#include "radii.hpp"
#include "thread_pool.hpp"
#include "walls.hpp"

namespace {

using granular::Box;
using granular::NeighbourList;
using granular::State;

constexpr double kSkin = 0.3;

double wrap(double v, double L) {
  v -= L * std::floor(v / L);
  return v >= L ? 0.0 : v;
}

struct Config {
  State s;
  Box box;
};

// n free grains of draw_radii(seed) at uniform positions, overlaps allowed, in a
// box of the given height (walls: the rows at 0 and height + 1, not added here).
void scatter(State& s, Box& box, int n, double height, std::uint64_t seed, std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  granular::RadiusDistribution rd;
  rd.seed = seed;
  const std::vector<double> radii = granular::draw_radii(rd, n);
  s.resize(n);
  s.n_free = n;
  if (box.periodic_y) {
    box.height = height;
  } else {
    box.y_bottom = 0.0;
    box.y_top = height + 1.0;
  }
  for (int i = 0; i < n; ++i) {
    s.radius[i] = radii[i];
    s.mass[i] = granular::grain_mass(radii[i], 0.5, granular::MassRule::Area);
    s.inv_mass[i] = 1.0 / s.mass[i];
    s.x[i] = u(gen) * box.width;
    s.y[i] = box.periodic_y ? u(gen) * box.height : 0.5 + u(gen) * height;
  }
}

// A random dense configuration. Free grains: uniform positions, overlaps
// allowed, plus a few on the engine's cell edges and at the period's ends.
Config random_config(int index) {
  std::mt19937_64 gen(1000 + index);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Config c;
  Box& box = c.box;
  box.periodic_y = index % 2 == 1;
  // Widths from 3.2 (one cell per period) and 4 (two) up to 12.
  const double widths[] = {3.2, 4.0, 5.5, 7.3, 10.0, 12.0};
  box.width = widths[index % 6];
  // Heights 4 to 10 (a period must exceed twice the list's reach, 2 (2 r_max + skin)
  // < 3.6), nu 0.7 to 1.0 (random positions, so overlapping: dense).
  const double height = 4.0 + 6.0 * u(gen);
  const double nu = 0.7 + 0.3 * u(gen);
  const int n = std::max(10, static_cast<int>(box.width * height * nu / (3.14159265358979 * 0.26)));
  State& s = c.s;
  scatter(s, box, n, height, 77 + index, gen);
  // The engine's cell grid (neighbour_list.cpp): cells of at least 2 r_max + skin.
  double r_max = s.radius.maxCoeff();
  if (!box.periodic_y) r_max = std::max(r_max, box.wall_radius);
  const double cutoff = 2.0 * r_max + kSkin;
  const int nx = std::max(1, static_cast<int>(std::floor(box.width / cutoff)));
  const double cx = box.width / nx;
  const double y_lo = box.periodic_y ? 0.0 : box.y_bottom;
  const double span = box.periodic_y ? box.height : box.y_top - box.y_bottom;
  const int ny = std::max(1, static_cast<int>(std::floor(span / cutoff)));
  const double cy = span / ny;
  int k = 0;
  auto place = [&](double x, double y) {
    if (k >= n) return;
    s.x[k] = x;
    s.y[k] = y;
    ++k;
  };
  const double x_top = std::nextafter(box.width, 0.0);
  place(0.0, s.y[0]);
  place(x_top, s.y[1]);
  for (int q = 1; q < nx; ++q) place(q * cx, s.y[k]);
  if (box.periodic_y) {
    const double y_top = std::nextafter(box.height, 0.0);
    place(s.x[k], 0.0);
    place(s.x[k], y_top);
    place(0.0, 0.0);
    place(x_top, y_top);
  }
  for (int q = 1; q < ny; ++q) place(s.x[k], y_lo + q * cy);
  place(cx, y_lo + cy);  // a cell corner
  if (!box.periodic_y) granular::append_wall_rows(s, box, 1.0, 1.0);
  return c;
}

struct Separation {
  double dx, dy, r2;
};

Separation separation(const State& s, const Box& box, int i, int j) {
  const double dx = granular::minimum_image(s.x[i] - s.x[j], box.width);
  double dy = s.y[i] - s.y[j];
  if (box.periodic_y) dy = granular::minimum_image(dy, box.height);
  return {dx, dy, dx * dx + dy * dy};
}

using PairSet = std::set<std::pair<int, int>>;

// Brute force: pairs i < j, i free (walls come after the free grains, so this
// excludes exactly the wall-wall pairs), closer than R_i + R_j + extra.
PairSet brute_force(const State& s, const Box& box, double extra) {
  PairSet out;
  for (int i = 0; i < s.n_free; ++i)
    for (int j = i + 1; j < s.size(); ++j) {
      const double reach = s.radius[i] + s.radius[j] + extra;
      if (separation(s, box, i, j).r2 < reach * reach) out.insert({i, j});
    }
  return out;
}

PairSet listed(const NeighbourList& list, int n_free) {
  PairSet out;
  for (int i = 0; i < n_free; ++i)
    for (int m = list.start()[i]; m < list.start()[i + 1]; ++m) out.insert({i, list.partner()[m]});
  return out;
}

void check_contacts(const State& s, const Box& box, const NeighbourList& list) {
  const granular::ContactLaw law{1.0, 1.0, false};
  const auto contacts = granular::find_contacts(s, box, list, law);
  const PairSet touching = brute_force(s, box, 0.0);
  PairSet found;
  for (const auto& c : contacts) {
    EXPECT_TRUE(found.insert({c.i, c.j}).second) << "contact listed twice: " << c.i << "-" << c.j;
    const Separation sep = separation(s, box, c.i, c.j);
    const double r = std::sqrt(sep.r2);
    EXPECT_NEAR(c.overlap, s.radius[c.i] + s.radius[c.j] - r, 1e-12);
    EXPECT_GT(c.overlap, 0.0);
    EXPECT_NEAR(c.nx, sep.dx / r, 1e-12);
    EXPECT_NEAR(c.ny, sep.dy / r, 1e-12);
  }
  EXPECT_EQ(found, touching);
}

TEST(NeighbourList, MatchesBruteForceOnRandomDenseConfigurations) {
  long long total_pairs = 0, total_contacts = 0, wall_contacts = 0, seam_contacts = 0;
  for (int index = 0; index < 50; ++index) {
    SCOPED_TRACE("configuration " + std::to_string(index));
    Config c = random_config(index);
    const State& s = c.s;
    NeighbourList list;
    list.build(s, c.box, kSkin);
    ASSERT_TRUE(list.valid());
    EXPECT_FALSE(list.needs_rebuild(s, c.box));
    ASSERT_EQ(list.start().size(), static_cast<std::size_t>(s.n_free) + 1);
    // Partners sorted, unique, above i.
    for (int i = 0; i < s.n_free; ++i)
      for (int m = list.start()[i]; m < list.start()[i + 1]; ++m) {
        EXPECT_GT(list.partner()[m], i);
        if (m > list.start()[i]) {
          EXPECT_LT(list.partner()[m - 1], list.partner()[m]);
        }
      }
    // Exactly the pairs within reach + skin.
    EXPECT_EQ(listed(list, s.n_free), brute_force(s, c.box, kSkin));
    check_contacts(s, c.box, list);
    total_pairs += static_cast<long long>(list.pair_count());
    for (const auto& [i, j] : brute_force(s, c.box, 0.0)) {
      ++total_contacts;
      wall_contacts += j >= s.n_free;
      seam_contacts += std::abs(s.x[i] - s.x[j]) > 0.5 * c.box.width ||
                       (c.box.periodic_y && std::abs(s.y[i] - s.y[j]) > 0.5 * c.box.height);
    }
  }
  std::printf("[neighbours] 50 configurations: %lld listed pairs, %lld contacts (%lld with walls, %lld across a "
              "seam)\n",
              total_pairs, total_contacts, wall_contacts, seam_contacts);
  // The configurations exercise what they should.
  EXPECT_GT(total_contacts, 2000);
  EXPECT_GT(wall_contacts, 100);
  EXPECT_GT(seam_contacts, 100);
}

TEST(NeighbourList, StaysValidForMovesBelowHalfTheSkin) {
  long long moved_across_seam = 0;
  for (int index = 0; index < 50; ++index) {
    SCOPED_TRACE("configuration " + std::to_string(index));
    Config c = random_config(index);
    State& s = c.s;
    const State built = s;
    NeighbourList list;
    list.build(s, c.box, kSkin);
    std::mt19937_64 gen(5000 + index);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    // Every free grain moves by up to 0.499 skin in a random direction.
    for (int i = 0; i < s.n_free; ++i) {
      const double len = 0.499 * kSkin * std::sqrt(u(gen)), phi = 6.283185307179586 * u(gen);
      const double x = s.x[i] + len * std::cos(phi);
      moved_across_seam += x < 0.0 || x >= c.box.width;
      s.x[i] = wrap(x, c.box.width);
      s.y[i] += len * std::sin(phi);
      if (c.box.periodic_y) s.y[i] = wrap(s.y[i], c.box.height);
    }
    EXPECT_FALSE(list.needs_rebuild(s, c.box));
    // The old list still holds every touching pair, and gives the same contacts.
    const PairSet old_list = listed(list, s.n_free);
    for (const auto& p : brute_force(s, c.box, 0.0))
      EXPECT_TRUE(old_list.count(p)) << "touching pair " << p.first << "-" << p.second << " missing";
    check_contacts(s, c.box, list);
    // One grain past skin/2 from where the list was built needs a rebuild.
    const int i = index % s.n_free;
    s.x[i] = wrap(built.x[i] + 0.501 * kSkin, c.box.width);
    s.y[i] = built.y[i];
    EXPECT_TRUE(list.needs_rebuild(s, c.box));
    list.invalidate();
    EXPECT_TRUE(list.needs_rebuild(s, c.box));
  }
  EXPECT_GT(moved_across_seam, 20);
}

// A list of more than NeighbourList::kParallelGrains free grains, built on one
// thread and on two, then rebuilt in the same object after every grain moved by
// up to two skins (cells refilled, allocations reused): both builds give the
// brute-force list, CSR for CSR, with rough walls and in a periodic box, across
// the seams. The pairs in reach and their order (partners ascending) define the
// list, so equal arrays are what keeps the force sums' order, and the bits.
TEST(NeighbourList, LargeListOnTwoThreadsAndRebuiltMatchesBruteForce) {
  granular::ThreadPool pool(2);
  for (const bool periodic : {false, true}) {
    SCOPED_TRACE(periodic ? "periodic" : "walls");
    std::mt19937_64 gen(periodic ? 11 : 12);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Box box;
    box.periodic_y = periodic;
    box.width = 150.0;
    const double height = 100.0;
    const int n = NeighbourList::kParallelGrains + 1500;  // nu about 0.9, overlapping
    State s;
    scatter(s, box, n, height, periodic ? 5 : 6, gen);
    if (!periodic) granular::append_wall_rows(s, box, 1.0, 1.0);
    auto csr = [](const State& st, const Box& b) {
      std::vector<int> start{0}, partner;
      for (int i = 0; i < st.n_free; ++i) {
        for (int j = i + 1; j < st.size(); ++j) {
          const double reach = st.radius[i] + st.radius[j] + kSkin;
          if (separation(st, b, i, j).r2 < reach * reach) partner.push_back(j);
        }
        start.push_back(static_cast<int>(partner.size()));
      }
      return std::make_pair(start, partner);
    };
    NeighbourList serial, threaded;
    for (int round = 0; round < 2; ++round) {
      SCOPED_TRACE("round " + std::to_string(round));
      serial.build(s, box, kSkin);
      threaded.build(s, box, kSkin, &pool);
      const auto [start, partner] = csr(s, box);
      EXPECT_EQ(serial.start(), start);
      EXPECT_EQ(serial.partner(), partner);
      EXPECT_EQ(threaded.start(), start);
      EXPECT_EQ(threaded.partner(), partner);
      long long seam = 0, wall = 0;
      for (int i = 0; i < n; ++i)
        for (int m = start[i]; m < start[i + 1]; ++m) {
          const int j = partner[m];
          seam += std::abs(s.x[i] - s.x[j]) > 0.5 * box.width ||
                  (periodic && std::abs(s.y[i] - s.y[j]) > 0.5 * box.height);
          wall += j >= n;
        }
      EXPECT_GT(seam, 100);
      if (!periodic) {
        EXPECT_GT(wall, 100);
      }
      for (int i = 0; i < n; ++i) {  // a move of up to two skins: other pairs next round
        s.x[i] = wrap(s.x[i] + 2.0 * kSkin * (2.0 * u(gen) - 1.0), box.width);
        const double y = s.y[i] + 2.0 * kSkin * (2.0 * u(gen) - 1.0);
        s.y[i] = periodic ? wrap(y, box.height) : std::clamp(y, 0.5, height + 0.5);
      }
    }
  }
}

// The boundary of needs_rebuild is skin/2 in the minimum image, for a move
// straight across the seam: 0.49 skin back across x = 0 is fine, 0.51 is not.
TEST(NeighbourList, RebuildThresholdAcrossTheSeam) {
  Box box;
  box.periodic_y = true;
  box.width = 6.0;
  box.height = 6.0;
  State s;
  s.resize(3);
  s.n_free = 3;
  s.x << 0.01, 3.0, 5.99;
  s.y << 5.99, 3.0, 0.01;
  s.radius.setConstant(0.5);
  s.mass.setConstant(1.0);
  s.inv_mass.setConstant(1.0);
  NeighbourList list;
  list.build(s, box, kSkin);
  // Grains 0 and 2 touch through the corner.
  EXPECT_EQ(listed(list, 3), (PairSet{{0, 2}}));
  State moved = s;
  moved.x[0] = wrap(0.01 - 0.49 * kSkin, box.width);
  moved.y[2] = wrap(0.01 - 0.49 * kSkin, box.height);
  EXPECT_FALSE(list.needs_rebuild(moved, box));
  moved.x[0] = wrap(0.01 - 0.51 * kSkin, box.width);
  EXPECT_TRUE(list.needs_rebuild(moved, box));
}

}  // namespace
