// Elastic moduli by linear response (moduli.hpp), checked three ways:
// - a compressed triangular crystal against its closed form (every site a centre
//   of inversion: no non-affine part);
// - a polydisperse packing 0.01 above its jamming point against finite strain
//   (finite_strain.hpp: the cell deformed, a simple shear through Lees-Edwards
//   images, relaxed by FIRE to certified rest, the measured stress change over
//   the strain), periodic and between walls;
// - states that are not rigid: no backbone (0 by definition), an unstable crystal
//   (a negative modulus and negative modes, reported, not clipped).
#include <gtest/gtest.h>

#include <cmath>

#include "granular/jamming.hpp"
#include "granular/mechanics.hpp"
#include "granular/moduli.hpp"
#include "granular/observables.hpp"
#include "finite_strain.hpp"
#include "mechanics_fixtures.hpp"

namespace {

using namespace granular;

// Closed forms for a triangular crystal of spacing a, overlap delta, k_n = 1:
// tension t = f / a = delta / a, P = sqrt(3) t, B = sqrt(3)/2 + P/2,
// G_simple = G_pure = sqrt(3)/4 - 3P/4 (docs/mechanics.md derives them).
struct CrystalForms {
  double p, bulk, shear;
};
CrystalForms crystal_forms(double a, double radius) {
  const double t = (2.0 * radius - a) / a, p = std::sqrt(3.0) * t;
  return {p, std::sqrt(3.0) / 2.0 + p / 2.0, std::sqrt(3.0) / 4.0 - 0.75 * p};
}

TEST(Moduli, TriangularCrystalMatchesItsClosedForm) {
  for (double a : {0.99, 0.95, 0.9}) {
    const World w = test::triangular_crystal(8, 8, a);
    const ElasticModuli m = elastic_moduli(w);
    const CrystalForms c = crystal_forms(a, 0.5);
    SCOPED_TRACE(a);
    EXPECT_EQ(m.backbone, 64);
    EXPECT_EQ(m.bonds, 3 * 64);
    EXPECT_NEAR(m.pressure, c.p, 1e-12);
    EXPECT_NEAR(m.bulk, c.bulk, 1e-10);
    EXPECT_NEAR(m.shear_simple, c.shear, 1e-10);
    EXPECT_NEAR(m.shear_pure, c.shear, 1e-10);
    // By symmetry the affine response is the whole response.
    EXPECT_NEAR(m.shear_simple, m.shear_simple_affine, 1e-10);
    EXPECT_NEAR(m.bulk, m.bulk_affine, 1e-10);
    EXPECT_EQ(m.negative_modes, 0);
    EXPECT_TRUE(m.note.empty()) << m.note;
  }
}

TEST(Moduli, OverCompressedCrystalIsUnstableAndSaysSo) {
  // G = sqrt(3)/4 - 3P/4 < 0 once the overlap passes a third of the spacing.
  const World w = test::triangular_crystal(8, 8, 0.7);
  const ElasticModuli m = elastic_moduli(w);
  EXPECT_NEAR(m.shear_simple, crystal_forms(0.7, 0.5).shear, 1e-10);
  EXPECT_LT(m.shear_simple, 0.0);
  EXPECT_GT(m.negative_modes, 0);
  EXPECT_NE(m.note.find("unstable"), std::string::npos) << m.note;
}

TEST(Moduli, NoBackboneMeansZeroByDefinition) {
  // Well below jamming FIRE takes every overlap away: nothing is rigid.
  const World w = test::packing_at("periodic", 100, 0.70, 1e-3);
  const ElasticModuli m = elastic_moduli(w);
  EXPECT_EQ(m.backbone, 0);
  EXPECT_EQ(m.bulk, 0.0);
  EXPECT_EQ(m.shear_simple, 0.0);
  EXPECT_EQ(m.shear_pure, 0.0);
  EXPECT_NE(m.note.find("no backbone"), std::string::npos);
}

TEST(Moduli, LinearResponseEqualsFiniteStrainPeriodic) {
  const World w = test::above_jamming("periodic", 200, 0.01);
  const ElasticModuli lr = elastic_moduli(w);
  const FiniteStrainModuli fs = finite_strain_moduli(w);
  ASSERT_GT(lr.backbone, 150);
  EXPECT_EQ(lr.negative_modes, 0);
  EXPECT_NEAR(lr.bulk / fs.bulk, 1.0, 1e-3) << lr.bulk << " vs " << fs.bulk;
  EXPECT_NEAR(lr.shear_simple / fs.shear_simple, 1.0, 1e-3) << lr.shear_simple << " vs " << fs.shear_simple;
  EXPECT_NEAR(lr.shear_pure / fs.shear_pure, 1.0, 1e-3) << lr.shear_pure << " vs " << fs.shear_pure;
  // The non-affine relaxation is most of the shear modulus near jamming: the
  // check would fail without it.
  EXPECT_LT(lr.shear_simple, 0.5 * lr.shear_simple_affine);
}

TEST(Moduli, LinearResponseEqualsFiniteStrainWithAnotherSpringConstant) {
  // k_n = 2.5 and gamma_n = 0.3: the moduli scale with k_n and the dashpot plays no part at rest.
  const World w = test::above_jamming("periodic", 150, 0.01, 1e-11, {"contact.k_n=2.5", "contact.gamma_n=0.3"});
  ASSERT_EQ(w.settings().law.k_n, 2.5);
  const ElasticModuli lr = elastic_moduli(w);
  const FiniteStrainModuli fs = finite_strain_moduli(w);
  EXPECT_NEAR(lr.bulk / fs.bulk, 1.0, 1e-3) << lr.bulk << " vs " << fs.bulk;
  EXPECT_NEAR(lr.shear_pure / fs.shear_pure, 1.0, 1e-3) << lr.shear_pure << " vs " << fs.shear_pure;
  EXPECT_NEAR(lr.shear_simple / fs.shear_simple, 1.0, 1e-3) << lr.shear_simple << " vs " << fs.shear_simple;
}

TEST(Moduli, LinearResponseEqualsFiniteStrainWalled) {
  const World w = test::above_jamming("seed", 150, 0.01);
  const ElasticModuli lr = elastic_moduli(w);
  const FiniteStrainModuli fs = finite_strain_moduli(w);
  ASSERT_GT(lr.backbone, 100);
  EXPECT_NEAR(lr.wall_normal_stiffness / fs.wall_normal_stiffness, 1.0, 1e-3)
      << lr.wall_normal_stiffness << " vs " << fs.wall_normal_stiffness;
  EXPECT_NEAR(lr.wall_shear_stiffness / fs.wall_shear_stiffness, 1.0, 1e-3)
      << lr.wall_shear_stiffness << " vs " << fs.wall_shear_stiffness;
  EXPECT_LT(lr.wall_shear_stiffness, lr.wall_shear_affine);
}

}  // namespace

namespace {

using namespace granular;

TEST(Mechanics, ThePolishMeasuresAMinimum) {
  // A state certified at the sweeps' 1e-3 is relaxed on before it is measured:
  // its moduli are those of the same packing relaxed directly to 1e-9.
  const World loose = test::above_jamming("periodic", 300, 1e-3, 1e-3);
  const World tight = test::above_jamming("periodic", 300, 1e-3, 1e-9);
  const Mechanics a = measure_mechanics(loose), b = measure_mechanics(tight);
  EXPECT_LE(a.force_balance, 1e-7);
  EXPECT_GT(a.polish_steps, 0);
  EXPECT_EQ(b.polish_steps, 0);  // already at 1e-9
  EXPECT_NEAR(a.moduli.bulk / b.moduli.bulk, 1.0, 1e-3);
  EXPECT_NEAR(a.moduli.shear_pure / b.moduli.shear_pure, 1.0, 1e-2);
  EXPECT_NEAR(a.lowest_eigenvalue / b.lowest_eigenvalue, 1.0, 1e-2);
  EXPECT_EQ(a.negative_modes, 0);
  EXPECT_TRUE(std::isfinite(a.isostatic_excess));
  EXPECT_NEAR(a.z_rattler_free, b.z_rattler_free, 0.02);
}

TEST(Mechanics, ThePolishTakesTheScenesForceFloor) {
  // The floor is the force scale's least value: one far above the contacts'
  // forces makes the loose state balanced already, where the default polishes.
  const World loose = test::above_jamming("periodic", 300, 1e-3, 1e-3);
  MechanicsOptions o;
  EXPECT_GT(measure_mechanics(loose, o).polish_steps, 0);
  o.force_floor = 1e3;
  EXPECT_EQ(measure_mechanics(loose, o).polish_steps, 0);
}

}  // namespace
