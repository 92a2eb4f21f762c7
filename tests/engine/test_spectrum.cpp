// The vibrational spectrum (spectrum.hpp):
// - a compressed triangular crystal's whole spectrum against its phonons in
//   closed form, D(q) = sum over the six neighbours of (1 - cos q.d) K_d / m;
// - the sparse shift-invert path against the dense one on polydisperse packings
//   (periodic and walled);
// - the eigenvalues-only path (no vectors) against the vector path, and D(omega)
//   by inertia counts against the eigenvalues' histogram;
// - participation: extended phonons against a mode localised on a light grain;
// - D(omega) normalised, omega* found on a packing above jamming, negative modes
//   counted, too many modes refused by name.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "granular/error.hpp"
#include "granular/moduli.hpp"
#include "granular/spectrum.hpp"
#include "hessian.hpp"
#include "mechanics_fixtures.hpp"

namespace {

using namespace granular;

Hessian hessian_of(const World& w) {
  const std::vector<Contact> c = w.contacts();
  return build_hessian(w.state(), c, find_rattlers(w.state(), c), w.settings().law.k_n);
}

// Every phonon omega^2 of the nx x ny crystal (unit masses, k_n = 1), ascending.
std::vector<double> crystal_phonons(int nx, int ny, double a, double radius) {
  const double pi = std::acos(-1.0), t = (2.0 * radius - a) / a;
  const double w = nx * a, h = ny * a * std::sqrt(3.0) / 2.0;
  std::vector<double> out;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const double qx = 2 * pi * i / w, qy = 2 * pi * j / h;
      Eigen::Matrix2d d = Eigen::Matrix2d::Zero();
      for (int k = 0; k < 6; ++k) {
        const double th = k * pi / 3;
        const Eigen::Vector2d n(std::cos(th), std::sin(th));
        const Eigen::Matrix2d kd = n * n.transpose() - t * (Eigen::Matrix2d::Identity() - n * n.transpose());
        d += (1.0 - std::cos(a * (qx * n.x() + qy * n.y()))) * kd;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(d);
      out.push_back(es.eigenvalues()[0]);
      out.push_back(es.eigenvalues()[1]);
    }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Spectrum, TriangularCrystalIsItsPhonons) {
  const int nx = 8, ny = 8;
  for (double a : {0.95, 0.7}) {  // stable, and over-compressed (negative branches)
    SCOPED_TRACE(a);
    const World w = test::triangular_crystal(nx, ny, a);
    const Spectrum sp = full_spectrum(w.state(), w.box(), hessian_of(w));
    std::vector<double> expected = crystal_phonons(nx, ny, a, 0.5);
    // The two translations (q = 0) are what full_spectrum removes.
    auto zero = std::min_element(expected.begin(), expected.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); });
    expected.erase(zero);
    zero = std::min_element(expected.begin(), expected.end(), [](double x, double y) { return std::fabs(x) < std::fabs(y); });
    expected.erase(zero);
    ASSERT_EQ(sp.eigenvalues.size(), expected.size());
    EXPECT_EQ(sp.trivial_removed, 2);
    for (std::size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(sp.eigenvalues[k], expected[k], 1e-10) << k;
    const long long negative = std::count_if(expected.begin(), expected.end(), [](double v) { return v < -1e-9; });
    EXPECT_EQ(sp.negative_modes, negative);
    EXPECT_EQ(elastic_moduli(w).negative_modes > 0, negative > 0);
  }
}

TEST(Spectrum, ShiftInvertEqualsDense) {
  for (const char* preset : {"periodic", "seed"}) {
    SCOPED_TRACE(preset);
    const World w = test::above_jamming(preset, 300, 0.01, 1e-9);
    const Hessian h = hessian_of(w);
    ASSERT_GT(h.dofs(), 400);  // the sparse path
    const Spectrum dense = full_spectrum(w.state(), w.box(), h);
    const Spectrum lanczos = lowest_modes(w.state(), w.box(), h, 12);
    EXPECT_NE(lanczos.method.find("Lanczos"), std::string::npos);
    ASSERT_EQ(lanczos.eigenvalues.size(), 12u);
    for (std::size_t k = 0; k < 12; ++k) {
      EXPECT_NEAR(lanczos.eigenvalues[k], dense.eigenvalues[k], 1e-9 * std::max(1.0, dense.eigenvalues.back()));
      // Same mode up to sign, where the eigenvalue is not degenerate.
      const bool alone = (k == 0 || dense.eigenvalues[k] - dense.eigenvalues[k - 1] > 1e-6) &&
                         dense.eigenvalues[k + 1] - dense.eigenvalues[k] > 1e-6;
      if (alone) {
        EXPECT_NEAR(std::fabs(lanczos.displacements.col(k).dot(dense.displacements.col(k))), 1.0, 1e-6) << k;
      }
      EXPECT_NEAR(lanczos.participation[k], dense.participation[k], 1e-6);
    }
    EXPECT_EQ(lanczos.negative_modes, dense.negative_modes);
    EXPECT_GT(lanczos.eigenvalues[0], 0.0);
  }
}

// Eigenvalues only (no vectors, no participation: dsyevd 'N') removes the two
// eigenvalues nearest 0 where the vector path removes the two modes most like
// a translation: the same spectrum, periodic (packings and the crystal,
// stable and over-compressed) and walled (nothing removed).
TEST(Spectrum, EigenvaluesOnlyEqualTheVectorPath) {
  std::vector<World> worlds = {test::above_jamming("periodic", 150, 1e-3, 1e-9),
                               test::above_jamming("periodic", 150, 0.03, 1e-9),
                               test::above_jamming("seed", 150, 0.01, 1e-9), test::triangular_crystal(8, 8, 0.95),
                               test::triangular_crystal(8, 8, 0.7)};
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    SCOPED_TRACE(i);
    const World& w = worlds[i];
    const Hessian h = hessian_of(w);
    const Spectrum with = full_spectrum(w.state(), w.box(), h, true, true);
    const Spectrum values = full_spectrum(w.state(), w.box(), h, false, false);
    ASSERT_EQ(values.eigenvalues.size(), with.eigenvalues.size());
    EXPECT_EQ(values.trivial_removed, with.trivial_removed);
    EXPECT_EQ(values.trivial_removed, w.box().periodic_y ? 2 : 0);
    EXPECT_EQ(values.negative_modes, with.negative_modes);
    EXPECT_EQ(values.displacements.size(), 0);
    const double scale = std::max(1.0, with.eigenvalues.back());
    for (std::size_t k = 0; k < with.eigenvalues.size(); ++k) {
      EXPECT_NEAR(values.eigenvalues[k], with.eigenvalues[k], 1e-10 * scale) << k;
      EXPECT_TRUE(std::isnan(values.participation[k]));
    }
    // Participation without the vectors kept: as with them.
    const Spectrum ratios = full_spectrum(w.state(), w.box(), h, false, true);
    EXPECT_EQ(ratios.displacements.size(), 0);
    for (std::size_t k = 0; k < with.participation.size(); ++k)
      EXPECT_NEAR(ratios.participation[k], with.participation[k], 1e-12) << k;
  }
}

// D(omega) by inertia counts (one sparse LDL^T per bin edge) has the bins the
// eigenvalues give, periodic and walled, and from it the same omega*.
TEST(Spectrum, InertiaCountsAreTheEigenvaluesHistogram) {
  std::vector<World> worlds = {test::above_jamming("periodic", 300, 1e-3, 1e-9),
                               test::above_jamming("periodic", 300, 0.03, 1e-9),
                               test::above_jamming("seed", 200, 0.01, 1e-9), test::triangular_crystal(10, 10, 0.95)};
  for (std::size_t i = 0; i < worlds.size(); ++i) {
    SCOPED_TRACE(i);
    const World& w = worlds[i];
    const Hessian h = hessian_of(w);
    const DensityOfStates dense = density_of_states(full_spectrum(w.state(), w.box(), h, false, false), 8);
    std::string method;
    const DensityOfStates counted = density_of_states_by_counting(w.state(), w.box(), h, 8, &method);
    EXPECT_EQ(method.rfind("inertia counts", 0), 0u) << method;
    EXPECT_EQ(counted.count, dense.count);
    ASSERT_EQ(counted.lower.size(), dense.lower.size());
    for (std::size_t b = 0; b < dense.lower.size(); ++b) {
      EXPECT_NEAR(counted.lower[b], dense.lower[b], 1e-12 * dense.lower[b]);
      EXPECT_NEAR(counted.density[b], dense.density[b], 1e-9 * dense.density[b] + 1e-15);
    }
    const double a = omega_star(dense), b = omega_star(counted);
    if (std::isnan(a)) EXPECT_TRUE(std::isnan(b));
    else EXPECT_NEAR(a, b, 1e-9 * a);
  }
}

TEST(Spectrum, ParticipationTellsExtendedFromLocalised) {
  World crystal = test::triangular_crystal(10, 10, 0.95);
  const Spectrum sp = full_spectrum(crystal.state(), crystal.box(), hessian_of(crystal));
  // Plane waves: 2/3 for one; mixtures of degenerate ones down to about 0.44.
  for (double p : sp.participation) EXPECT_GT(p, 0.4);
  // One grain a hundred times lighter: the highest mode rattles it alone.
  State s = crystal.state();
  s.mass[37] = 0.01;
  const Spectrum light = full_spectrum(s, crystal.box(), hessian_of(crystal));
  EXPECT_LT(light.participation.back(), 0.05);
  EXPECT_GT(std::fabs(light.displacements(2 * 37, light.displacements.cols() - 1)) +
                std::fabs(light.displacements(2 * 37 + 1, light.displacements.cols() - 1)),
            0.9);
}

TEST(Spectrum, DensityOfStatesIsNormalisedAndHasACrossover) {
  const World w = test::above_jamming("periodic", 400, 0.03, 1e-9);
  const Spectrum sp = full_spectrum(w.state(), w.box(), hessian_of(w), false);
  const DensityOfStates d = density_of_states(sp, 8);
  ASSERT_GT(d.density.size(), 8u);
  double integral = 0.0;
  long long counted = 0;
  for (std::size_t b = 0; b < d.density.size(); ++b) integral += d.density[b] * (d.upper[b] - d.lower[b]), counted += d.count[b];
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_EQ(counted, static_cast<long long>(sp.eigenvalues.size()) - sp.negative_modes);
  const double ws = omega_star(d);
  EXPECT_TRUE(std::isfinite(ws));
  EXPECT_GT(ws, std::sqrt(sp.eigenvalues.front()));
  EXPECT_LT(ws, std::sqrt(sp.eigenvalues.back()));
}

TEST(Spectrum, TooManyModesAreRefusedByName) {
  const World w = test::triangular_crystal(6, 6, 0.95);
  const Hessian h = hessian_of(w);
  try {
    lowest_modes(w.state(), w.box(), h, 71);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Scene);
    const std::string what = e.what();
    EXPECT_NE(what.find("--modes 71"), std::string::npos) << what;
    EXPECT_NE(what.find("70 non-trivial modes"), std::string::npos) << what;
  }
  EXPECT_EQ(lowest_modes(w.state(), w.box(), h, 70).eigenvalues.size(), 70u);
}

}  // namespace

namespace {

using namespace granular;

// A D(omega) on the program's bins: `d(omega)` modes per unit omega.
template <class F>
DensityOfStates synthetic_dos(F&& d, double scale) {
  DensityOfStates out;
  for (int k = -32; k < 4; ++k) {
    const double lo = std::pow(10.0, k / 8.0), hi = std::pow(10.0, (k + 1) / 8.0);
    const long long c = std::llround(scale * d(std::sqrt(lo * hi)) * (hi - lo));
    out.lower.push_back(lo), out.upper.push_back(hi), out.centre.push_back(std::sqrt(lo * hi));
    out.count.push_back(c), out.density.push_back(0.0);
  }
  return out;
}

TEST(Spectrum, OmegaStarIsWhereThePlateauBegins) {
  for (double w_star : {0.01, 0.03, 0.1}) {
    SCOPED_TRACE(w_star);
    // A plateau up to 1, a peak above, and below omega* a tail of sparser
    // modes: D ~ omega (Debye-like in 2D) gives half of omega*, D ~ omega^2 two
    // thirds; either way omega* itself to a constant factor.
    const auto tail = [&](double w) { return w < w_star ? w / w_star : w < 1.0 ? 1.0 : 3.0; };
    EXPECT_NEAR(omega_star(synthetic_dos(tail, 1e6)) / w_star, 0.5, 0.03);
    const auto steep = [&](double w) { return w < w_star ? (w / w_star) * (w / w_star) : w < 1.0 ? 1.0 : 3.0; };
    EXPECT_NEAR(omega_star(synthetic_dos(steep, 1e6)) / w_star, 2.0 / 3.0, 0.03);
  }
  // On the plateau down to the lowest mode (a finite packing at jamming): no
  // mode lies below the plateau's start, so there is no crossover to resolve.
  const auto flat = [](double w) { return w < 1.2e-3 ? 0.0 : w < 1.0 ? 1.0 : 3.0; };
  EXPECT_TRUE(std::isnan(omega_star(synthetic_dos(flat, 1e4))));
  // Too few modes to tell.
  EXPECT_TRUE(std::isnan(omega_star(synthetic_dos(flat, 1.0))));
}

TEST(Spectrum, UnstableStatesListTheirLowestModesOnTheSparsePathToo) {
  // 16 x 16 over-compressed crystal: 512 rows, the shift-invert path; its most
  // negative omega^2 and its count of negative modes are the dense solver's.
  const World w = test::triangular_crystal(16, 16, 0.70);
  const std::vector<Contact> c = w.contacts();
  const Hessian h = build_hessian(w.state(), c, find_rattlers(w.state(), c), 1.0);
  const Spectrum dense = full_spectrum(w.state(), w.box(), h);
  const Spectrum sparse = lowest_modes(w.state(), w.box(), h, 6);
  ASSERT_GT(dense.negative_modes, 0);
  EXPECT_NE(sparse.method.find("Lanczos"), std::string::npos);
  EXPECT_EQ(sparse.negative_modes, dense.negative_modes);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(sparse.eigenvalues[k], dense.eigenvalues[k], 1e-8) << k;
  EXPECT_LT(sparse.eigenvalues[0], -0.1);
  EXPECT_EQ(elastic_moduli(w).negative_modes, dense.negative_modes);
}

}  // namespace
