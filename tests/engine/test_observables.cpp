// What is measured at a relaxed state (docs/physics.md, "What is measured"), and the
// nu grid the protocol measures it on.
//
//  - The grid: the k-th row is taken with the walls (or the periodic box) exactly
//    at nu_k = nu_start + k step, the nu measured from the box equals nu_k to
//    1e-12, and the grid indices run 0, 1, ..., K with none missing or repeated
//    (no fmod tolerance hack, docs/physics.md, The protocol).
//  - disk_band_area against numerical integration, the whole disk and the edge
//    cases; nu_bulk from it.
//  - find_rattlers on hand-built contact graphs: fewer than 3 contacts makes a
//    rattler, removing it can strand a neighbour (cascade), walls never go.
//  - Z counts a free-wall contact once, a free-free contact twice.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/observables.hpp"
#include "granular/presets.hpp"
#include "walls.hpp"

namespace {

using granular::Contact;
using granular::Experiment;
using granular::Measurement;
using granular::State;

constexpr double kPi = 3.14159265358979323846;

void check_grid(const Experiment& e, long long expected_rows) {
  const auto& p = e.settings().protocol;
  const auto& rows = e.rows();
  ASSERT_EQ(static_cast<long long>(rows.size()), expected_rows);
  std::set<long long> seen;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Measurement& m = rows[k];
    EXPECT_EQ(m.grid_index, static_cast<long long>(k)) << "a grid point is missing or repeated";
    EXPECT_EQ(m.index, static_cast<long long>(k));
    EXPECT_TRUE(seen.insert(m.grid_index).second);
    const double nu_k = p.nu_start + static_cast<double>(m.grid_index) * p.step;
    EXPECT_NEAR(m.nu, nu_k, 1e-12) << "row " << k;
    EXPECT_NEAR(e.nu_of_grid(m.grid_index), nu_k, 1e-15);
    if (k > 0) {
      EXPECT_GT(m.step, rows[k - 1].step);
    }
  }
  EXPECT_NEAR(rows.back().nu, p.nu_end, 1e-12);
  EXPECT_NEAR(e.nu(), p.nu_end, 1e-12);
}

TEST(NuGrid, SeedPresetRowsOnTheGrid) {
  Experiment e(granular::load_preset("seed"));
  while (!e.done()) e.advance(100000);
  check_grid(e, 16);  // 0.75, 0.76, ..., 0.90
}

// A coarser step that does not divide the range in binary (0.03: 0.75 + 5 * 0.03
// = 0.9 only approximately in floating point) and affine compression.
TEST(NuGrid, OtherStepAndAffineMode) {
  Experiment e(granular::load_preset("seed", {"protocol.step=0.03", "protocol.mode=\"affine\""}));
  while (!e.done()) e.advance(100000);
  check_grid(e, 6);
}

// The periodic box, compressed isotropically: the box area follows the grid too.
TEST(NuGrid, PeriodicBoxRowsOnTheGrid) {
  Experiment e(granular::load_preset("periodic", {"grains.count=150", "box.width=13.0", "protocol.nu_end=0.84"}));
  while (!e.done()) e.advance(100000);
  check_grid(e, 5);  // 0.80 ... 0.84
  const granular::Box& box = e.world().box();
  const State& s = e.world().state();
  EXPECT_NEAR(kPi * s.radius.head(s.n_free).square().sum() / (box.width * box.height), 0.84, 1e-12);
}

// The area of a disk between two heights by integrating the chord,
// 2 sqrt(r^2 - (y - yc)^2) dy, with y = yc + r sin(t): 2 r^2 cos^2(t) dt, smooth, so
// Simpson's rule on 2000 intervals is exact to ~1e-14. Independent of the closed
// form (circular segments) the engine uses.
double band_area_numeric(double yc, double r, double a, double b) {
  const double lo = std::max(a, yc - r), hi = std::min(b, yc + r);
  if (hi <= lo) return 0.0;
  const double t0 = std::asin(std::clamp((lo - yc) / r, -1.0, 1.0));
  const double t1 = std::asin(std::clamp((hi - yc) / r, -1.0, 1.0));
  const int K = 2000;
  const double h = (t1 - t0) / K;
  double sum = 0.0;
  for (int k = 0; k <= K; ++k) {
    const double t = t0 + k * h, c = std::cos(t);
    sum += (k == 0 || k == K ? 1.0 : (k % 2 ? 4.0 : 2.0)) * 2.0 * r * r * c * c;
  }
  return sum * h / 3.0;
}

TEST(Observables, DiskBandAreaAgainstIntegration) {
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const double r = 0.2 + 0.6 * u(gen);
    const double yc = 5.0 * u(gen);
    double a = yc + (u(gen) * 3.0 - 1.5) * r, b = yc + (u(gen) * 3.0 - 1.5) * r;
    if (a > b) std::swap(a, b);
    EXPECT_NEAR(granular::disk_band_area(yc, r, a, b), band_area_numeric(yc, r, a, b), 1e-12)
        << "yc " << yc << " r " << r << " band [" << a << ", " << b << "]";
  }
}

TEST(Observables, DiskBandAreaEdgeCases) {
  const double r = 0.37, yc = 2.0, full = kPi * r * r;
  EXPECT_NEAR(granular::disk_band_area(yc, r, -10.0, 10.0), full, 1e-15);        // whole disk
  EXPECT_NEAR(granular::disk_band_area(yc, r, yc - r, yc + r), full, 1e-15);     // band = the disk's extent
  EXPECT_NEAR(granular::disk_band_area(yc, r, yc, 10.0), 0.5 * full, 1e-15);     // upper half
  EXPECT_NEAR(granular::disk_band_area(yc, r, -10.0, yc), 0.5 * full, 1e-15);    // lower half
  EXPECT_EQ(granular::disk_band_area(yc, r, yc + r, yc + 2.0), 0.0);             // tangent from above
  EXPECT_EQ(granular::disk_band_area(yc, r, yc - 3.0, yc - r), 0.0);             // tangent from below
  EXPECT_EQ(granular::disk_band_area(yc, r, 5.0, 6.0), 0.0);                     // far away
  EXPECT_EQ(granular::disk_band_area(yc, r, 2.1, 2.1), 0.0);                     // empty band
  EXPECT_EQ(granular::disk_band_area(yc, r, 2.2, 2.1), 0.0);                     // reversed band
  // A thin slice through the centre: width 2r times its height, to second order.
  const double h = 1e-6;
  EXPECT_NEAR(granular::disk_band_area(yc, r, yc - h / 2, yc + h / 2), 2.0 * r * h, 1e-15);
  // Additivity: bands that partition the disk add up to it.
  double sum = 0.0;
  for (int k = 0; k < 7; ++k) sum += granular::disk_band_area(yc, r, yc - r + k * (2 * r / 7), yc - r + (k + 1) * (2 * r / 7));
  EXPECT_NEAR(sum, full, 1e-14);
}

Contact contact(int i, int j) {
  Contact c;
  c.i = i, c.j = j, c.overlap = 0.01, c.force = 0.01;
  return c;
}

State state_with(int n_free, int n_walls) {
  State s;
  s.resize(n_free + n_walls);
  s.n_free = n_free;
  for (int i = n_free; i < n_free + n_walls; ++i) s.kind[i] = granular::GrainKind::Bottom;
  return s;
}

// 0-3: a complete graph K4 (3 contacts each), 3 also touches wall 7.
// 4: touches 0 and 5 only: 2 contacts, a rattler.
// 5: touches 4 and both walls: 3 contacts, but once 4 is removed only 2: a rattler
//    by cascade.
// 6: touches nothing: a rattler.
TEST(Observables, RattlersOnAHandBuiltGraph) {
  const State s = state_with(7, 2);
  const std::vector<Contact> contacts = {contact(0, 1), contact(0, 2), contact(0, 3), contact(1, 2),
                                         contact(1, 3), contact(2, 3), contact(3, 7), contact(0, 4),
                                         contact(4, 5), contact(5, 7), contact(5, 8)};
  const granular::Rattlers r = granular::find_rattlers(s, contacts);
  ASSERT_EQ(r.is_rattler.size(), 7u);
  const std::vector<char> expected = {0, 0, 0, 0, 1, 1, 1};
  EXPECT_EQ(r.is_rattler, expected);
  EXPECT_EQ(r.count, 3);
  // Kept: K4 (6 contacts, 2 ends each) and 3-wall (1 end): 13 ends on 4 grains.
  EXPECT_EQ(r.backbone_contacts, 7);
  EXPECT_DOUBLE_EQ(r.z, 13.0 / 4.0);
}

// A ring of grains each touching its two neighbours: 2 contacts each, all
// rattlers. And a graph where wall contacts hold grains in: a triangle 0-1-2 with
// each corner on a wall particle (3 contacts each, kept); grain 6 on two wall
// particles and on 0 (kept); grain 7 on 6 and 0 only (removed, which leaves 6
// with 3); grains 3, 4, 5 touch nothing.
TEST(Observables, RattlerCascadeAndWallsNeverRemoved) {
  {
    const State s = state_with(5, 0);
    std::vector<Contact> ring;
    for (int i = 0; i < 5; ++i) ring.push_back(i < 4 ? contact(i, i + 1) : contact(0, 4));
    const granular::Rattlers r = granular::find_rattlers(s, ring);
    EXPECT_EQ(r.count, 5);
    EXPECT_EQ(r.backbone_contacts, 0);
    EXPECT_EQ(r.z, 0.0);
  }
  {
    const State s = state_with(8, 3);  // wall particles 8, 9, 10
    const std::vector<Contact> c = {contact(0, 1), contact(1, 2), contact(0, 2), contact(0, 8),
                                    contact(1, 9), contact(2, 10), contact(6, 8), contact(6, 9),
                                    contact(0, 6), contact(6, 7), contact(0, 7)};
    const granular::Rattlers r = granular::find_rattlers(s, c);
    const std::vector<char> expected = {0, 0, 0, 1, 1, 1, 0, 1};
    EXPECT_EQ(r.is_rattler, expected);
    EXPECT_EQ(r.count, 4);
    // Kept: the triangle's 3 and 0-6 (8 ends), five free-wall contacts (5 ends): 13
    // ends on 4 grains. Walls are never counted as grains nor removed.
    EXPECT_EQ(r.backbone_contacts, 9);
    EXPECT_DOUBLE_EQ(r.z, 13.0 / 4.0);
  }
}

// measure() on a hand-built world: two free grains touching each other, grain 0
// also touching the bottom wall particle below it. Z = (2 + 1) / 2: the free-wall
// contact has one free end. The stresses and pressures follow from the two
// contact forces by hand.
TEST(Observables, MeasureCountsWallContactsOnce) {
  granular::Box box;
  box.periodic_y = false;
  box.width = 10.0;
  box.y_bottom = 0.0;
  box.y_top = 12.0;
  State s;
  s.resize(2);
  s.n_free = 2;
  s.radius << 0.5, 0.4;
  s.mass << 1.0, 0.64;
  s.inv_mass = 1.0 / s.mass;
  s.x << 5.5, 5.5 + 0.6;  // above the wall particle at x = 5.5
  s.y << 0.95, 0.95 + 0.6;
  granular::append_wall_rows(s, box, 1.0, 1.0);
  granular::WorldSettings ws;
  ws.law = granular::ContactLaw{1.0, 1.0, false};
  granular::World w(s, box, ws);
  const Measurement m = granular::measure(w, 2.0);
  EXPECT_EQ(m.contacts, 2);
  EXPECT_EQ(m.wall_contacts, 1);
  EXPECT_DOUBLE_EQ(m.z, 1.5);
  EXPECT_EQ(m.rattlers, 2);
  // Grain-wall: overlap 1.0 - 0.95; grain-grain: 0.9 - 0.6 sqrt(2).
  const double d_wall = 0.05, d_pair = 0.9 - 0.6 * std::sqrt(2.0);
  EXPECT_NEAR(m.potential, 0.5 * (d_wall * d_wall + d_pair * d_pair), 1e-14);
  // At rest, f = k delta. sigma_yy = sum f n_y b_y / (W (y_top - y_bottom)).
  const double syy = d_wall * 1.0 * 0.95 + d_pair * (1.0 / std::sqrt(2.0)) * 0.6;
  EXPECT_NEAR(m.stress_yy, syy / (10.0 * 12.0), 1e-15);
  // Only the bottom wall is loaded: by the grain-wall force, per unit width.
  EXPECT_NEAR(m.pressure_bottom, d_wall / 10.0, 1e-15);
  EXPECT_EQ(m.pressure_top, 0.0);
  EXPECT_NEAR(m.nu, kPi * (0.25 + 0.16) / (10.0 * (12.0 - 1.0)), 1e-15);
  // The bulk band [2.5, 9.5] misses both grains (they reach 1.95 at most).
  EXPECT_EQ(m.nu_bulk, 0.0);
}

// nu_bulk over a real packing equals the sum of exact disk-band areas over the
// band bulk_margin away from the walls' surfaces.
TEST(Observables, BulkPackingFractionFromBandAreas) {
  // Jammed (nu = 0.88), so the grains are pressed against the rough walls.
  Experiment e(granular::load_preset("seed", {"protocol.nu_end=0.88"}));
  while (!e.done()) e.advance(100000);
  const State& s = e.world().state();
  const granular::Box& box = e.world().box();
  const double a = box.y_bottom + box.wall_radius + 2.0, b = box.y_top - box.wall_radius - 2.0;
  double area = 0.0;
  for (int i = 0; i < s.n_free; ++i) area += band_area_numeric(s.y[i], s.radius[i], a, b);
  const Measurement m = granular::measure(e.world(), 2.0);
  EXPECT_NEAR(m.nu_bulk, area / (box.width * (b - a)), 1e-12);
  EXPECT_NEAR(m.nu, 0.88, 1e-12);
  // A band reaching the wall rows' centre lines holds every grain whole (none
  // reaches below a wall row's centre line, even nestled in a pocket), so the
  // band areas add up to all the free grains' area. (Which of nu and nu_bulk is
  // larger depends on the height convention: grains in the wall pockets count in
  // nu but their pockets lie outside its height, so no ordering is asserted.)
  const Measurement whole = granular::measure(e.world(), -box.wall_radius);
  EXPECT_NEAR(whole.nu_bulk, m.nu * box.packing_height() / (box.y_top - box.y_bottom), 1e-12);
}

}  // namespace
