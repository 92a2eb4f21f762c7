// Settings::validate(): each key's own rules and the rules across keys, every
// message naming the key, the value, the rule and the fix.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "granular/relaxation.hpp"
#include "granular/settings.hpp"

using namespace granular;

namespace {

bool contains(const std::vector<std::string>& problems, const std::string& needle) {
  for (const auto& p : problems)
    if (p.find(needle) != std::string::npos) return true;
  return false;
}

// A problem naming `key` is reported for `s` (and the message carries `value`).
void expect_invalid(const Settings& s, const std::string& key, const std::string& value) {
  const auto problems = s.validate();
  bool found = false;
  for (const auto& p : problems)
    if (p.find(key + " = " + value) != std::string::npos) found = true;
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_TRUE(found) << "no problem '" << key << " = " << value << "' in:\n" << all;
}

}  // namespace

TEST(SettingsValidate, DefaultsAreValid) { EXPECT_TRUE(Settings{}.validate().empty()); }

TEST(SettingsValidate, EnumNames) {
  EXPECT_STREQ(to_string(Boundary::RoughWalls), "walls");
  EXPECT_STREQ(to_string(Boundary::Periodic), "periodic");
  EXPECT_STREQ(to_string(DampingVelocity::HalfStep), "half-step");
  EXPECT_STREQ(to_string(DampingVelocity::Predicted), "predicted");
  EXPECT_STREQ(to_string(DampingVelocity::Corrected), "corrected");
  EXPECT_STREQ(to_string(CompressionMode::Jump), "jump");
  EXPECT_STREQ(to_string(CompressionMode::Affine), "affine");
  EXPECT_STREQ(to_string(StepUnit::PackingFraction), "nu");
  EXPECT_STREQ(to_string(StepUnit::WallDisplacement), "displacement");
  EXPECT_STREQ(to_string(MassRule::Area), "area");
  EXPECT_STREQ(to_string(MassRule::SeedLinear), "seed-linear");
}

// One table per enum (settings.hpp): to_string, the reader's names, the list a
// message quotes and the range a checkpoint accepts all come from it.
TEST(SettingsValidate, EnumTablesNameEachValueOnce) {
  for (const EnumName<Relaxation>& n : enum_names<Relaxation>) {
    EXPECT_STREQ(to_string(n.value), n.name);
    EXPECT_EQ(enum_from_name<Relaxation>(n.name), n.value);
    EXPECT_TRUE(is_enum_value<Relaxation>(static_cast<long long>(n.value)));
  }
  EXPECT_STREQ(to_string(static_cast<Relaxation>(7)), "unknown");
  EXPECT_FALSE(enum_from_name<Relaxation>("Fire").has_value());
  EXPECT_FALSE(is_enum_value<TrajectoryFormat>(2));
  EXPECT_EQ(enum_name_list<DampingVelocity>(), "\"half-step\", \"predicted\" or \"corrected\"");
  EXPECT_EQ(enum_name_list<Boundary>(), "\"walls\" or \"periodic\"");
  EXPECT_STREQ(kRelaxationNames[2].label, "dashpot then FIRE");  // the GUI's
  // The relaxer's phase too: the checkpoint's range and the live status's label.
  EXPECT_TRUE(is_enum_value<RelaxPhase>(1));
  EXPECT_FALSE(is_enum_value<RelaxPhase>(2));
  EXPECT_STREQ(label_of(RelaxPhase::Fire), "FIRE");
  EXPECT_STREQ(label_of(RelaxPhase::Dashpot), "dashpot MD");
  EXPECT_STREQ(label_of(static_cast<RelaxPhase>(9)), "unknown");
  // A value outside its table (a cast; the reader makes none) is named.
  Settings cast;
  cast.protocol.rest = static_cast<RestCriterion>(5);
  const auto p = cast.validate();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "protocol.rest has an unknown value: must be \"certified\" or \"kinetic\"");
}

TEST(SettingsValidate, MessageNamesKeyValueRangeAndFix) {
  Settings s;
  s.contact.k_n = -1;
  const auto p = s.validate();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0], "contact.k_n = -1: must be a positive finite number (the seed uses 1)");
}

TEST(SettingsValidate, Box) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.box.width = 0; }), "box.width", "0");
  expect_invalid(with([&](Settings& s) { s.box.width = nan; }), "box.width", "nan");
  expect_invalid(with([](Settings& s) { s.box.wall_spacing = 0; }), "box.wall_spacing", "0");
  expect_invalid(with([](Settings& s) { s.box.wall_radius = -0.5; }), "box.wall_radius", "-0.5");
  expect_invalid(with([&](Settings& s) { s.box.wall_mass = inf; }), "box.wall_mass", "inf");
  expect_invalid(with([](Settings& s) { s.box.bulk_margin = -0.1; }), "box.bulk_margin", "-0.1");
  expect_invalid(with([](Settings& s) { s.box.aspect = 0; }), "box.aspect", "0");
  // It shaped nothing (issue 30, item 15): only the value older files hold loads.
  expect_invalid(with([](Settings& s) { s.box.aspect = 2; }), "box.aspect", "2");
  EXPECT_TRUE(with([](Settings& s) { s.box.bulk_margin = 0; }).validate().empty());
}

TEST(SettingsValidate, Grains) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.grains.count = 0; }), "grains.count", "0");
  expect_invalid(with([](Settings& s) { s.grains.count = 10'000'001; }), "grains.count", "10000001");
  EXPECT_TRUE(with([](Settings& s) { s.grains.count = 10'000'000; }).validate().empty());
  // With a configuration file the count is not used.
  EXPECT_TRUE(with([](Settings& s) {
                s.grains.count = 0;
                s.grains.initial_configuration = "pack.csv";
              }).validate().empty());
  expect_invalid(with([&](Settings& s) { s.grains.radii.mean = nan; }), "grains.radii.mean", "nan");
  expect_invalid(with([](Settings& s) { s.grains.radii.sd = -0.1; }), "grains.radii.sd", "-0.1");
  expect_invalid(with([](Settings& s) { s.grains.radii.min = 0; }), "grains.radii.min", "0");
  expect_invalid(with([](Settings& s) { s.grains.radii.min = 0.6; }), "grains.radii.min", "0.6");
  expect_invalid(with([](Settings& s) { s.grains.radii.max = 0.4; }), "grains.radii.max", "0.4");
  expect_invalid(with([&](Settings& s) { s.grains.radii.max = nan; }), "grains.radii.max", "nan");
  expect_invalid(with([](Settings& s) { s.grains.placement_packing = 0; }), "grains.placement_packing", "0");
  expect_invalid(with([](Settings& s) { s.grains.placement_packing = 0.61; }), "grains.placement_packing",
                 "0.61");
  EXPECT_TRUE(with([](Settings& s) { s.grains.placement_packing = 0.6; }).validate().empty());
  EXPECT_TRUE(with([](Settings& s) { s.grains.radii.sd = 0; }).validate().empty());
}

// Radii are redrawn outside [min, max]: a range that keeps no draw would redraw for
// ever (min = max with sd > 0, or an sd that dwarfs the range).
TEST(SettingsValidate, RadiusRangeThatTheDrawsCannotFillIsRefused) {
  auto with = [](auto f) { Settings s; f(s); return s; };
  const auto point = with([](Settings& s) { s.grains.radii.min = s.grains.radii.max = s.grains.radii.mean; });
  const auto problems = point.validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("grains.radii.sd = 0.1"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("fraction 0 of the normal draws"), std::string::npos) << problems[0];
  EXPECT_NE(problems[0].find("set grains.radii.sd = 0"), std::string::npos) << problems[0];
  const auto wide = with([](Settings& s) { s.grains.radii.sd = 1e300; }).validate();
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_NE(wide[0].find("grains.radii.sd = 1e+300"), std::string::npos) << wide[0];
  // The same point range with sd = 0 is equal radii, and a range that keeps a
  // few 1e-3 of the draws is slow but finishes.
  EXPECT_TRUE(with([](Settings& s) {
                s.grains.radii.min = s.grains.radii.max = s.grains.radii.mean;
                s.grains.radii.sd = 0;
              }).validate().empty());
  EXPECT_TRUE(with([](Settings& s) {
                s.grains.radii.min = 0.5;
                s.grains.radii.max = 0.501;
                s.grains.radii.sd = 0.1;  // keeps 0.004 of the draws
              }).validate().empty());
}

// The model is dimensionless with k_n = 1: a stiffness far from it puts the absolute
// thresholds out of reach (k_n = 1e300 relaxed for ever).
TEST(SettingsValidate, StiffnessFarFromTheUnitIsRefused) {
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.contact.k_n = 1e300; }), "contact.k_n", "1e+300");
  expect_invalid(with([](Settings& s) { s.contact.k_n = 1e-9; }), "contact.k_n", "1e-09");
  EXPECT_TRUE(with([](Settings& s) { s.contact.k_n = 1000; }).validate().empty());
}

// Fewer grains than one layer at nu_end (or a box far too wide) is named as that,
// with a count or a width that works, not as a bulk margin that is too large.
TEST(SettingsValidate, FewerGrainsThanOneLayerAreNamed) {
  auto with = [](auto f) { Settings s; f(s); return s; };
  const auto few = with([](Settings& s) { s.grains.count = 3; }).validate();
  ASSERT_EQ(few.size(), 1u);
  EXPECT_NE(few[0].find("grains.count = 3 in box.width = 10"), std::string::npos) << few[0];
  EXPECT_NE(few[0].find("raise grains.count to at least 17"), std::string::npos) << few[0];
  const auto wide = with([](Settings& s) { s.box.width = 1e300; }).validate();
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_NE(wide[0].find("narrow box.width to at most 61.3"), std::string::npos) << wide[0];
  EXPECT_EQ(wide[0].find("raise grains.count"), std::string::npos) << wide[0];  // beyond the engine's limit
  EXPECT_TRUE(with([](Settings& s) { s.grains.count = 17; s.box.bulk_margin = 0; }).validate().empty());
}

// A sweep of millions of relaxations would not end: refused with the step it needs.
TEST(SettingsValidate, SweepThatCouldNotEndIsRefused) {
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.protocol.step = 1e-9; }), "protocol.step", "1e-09");
  EXPECT_TRUE(with([](Settings& s) {  // 0.15 / 1.6e-7 + 1 states: within the limit
                s.protocol.step = 1.6e-7;
              }).validate().empty());
  expect_invalid(with([](Settings& s) {
                   s.protocol.step_unit = StepUnit::WallDisplacement;
                   s.protocol.step = 1e-9;
                 }),
                 "protocol.step", "1e-09");
}

// nu_bulk is measured between the margins: a margin that eats the packing at
// nu_end leaves nothing (nu_bulk = NaN in every row).
TEST(SettingsValidate, BulkMarginThatLeavesNoBulkIsRefused) {
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.box.bulk_margin = 100; }), "box.bulk_margin", "100");
  EXPECT_TRUE(with([](Settings& s) { s.box.bulk_margin = 3; }).validate().empty());
  expect_invalid(with([](Settings& s) {  // a periodic box has no margins to set
                   s.box.boundary = Boundary::Periodic;
                   s.box.bulk_margin = 100;
                 }),
                 "box.bulk_margin", "100");
}

TEST(SettingsValidate, ContactAndTime) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.contact.k_n = 0; }), "contact.k_n", "0");
  expect_invalid(with([](Settings& s) { s.contact.gamma_n = -1; }), "contact.gamma_n", "-1");
  expect_invalid(with([&](Settings& s) { s.contact.gamma_n = nan; }), "contact.gamma_n", "nan");
  EXPECT_TRUE(with([](Settings& s) { s.contact.gamma_n = 0; }).validate().empty());
  expect_invalid(with([](Settings& s) { s.time.dt = -1e-3; }), "time.dt", "-0.001");
  expect_invalid(with([&](Settings& s) { s.time.dt = nan; }), "time.dt", "nan");
  expect_invalid(with([](Settings& s) { s.time.dt_fraction = 0; }), "time.dt_fraction", "0");
  expect_invalid(with([](Settings& s) { s.time.dt_fraction = 0.51; }), "time.dt_fraction", "0.51");
  EXPECT_TRUE(with([](Settings& s) { s.time.dt_fraction = 0.5; }).validate().empty());
  EXPECT_TRUE(with([](Settings& s) { s.time.dt = 0.01; }).validate().empty());
}

TEST(SettingsValidate, Protocol) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto f) { Settings s; f(s); return s; };
  expect_invalid(with([](Settings& s) { s.protocol.step = 0; }), "protocol.step", "0");
  expect_invalid(with([](Settings& s) { s.protocol.step = 0.2; }), "protocol.step", "0.2");
  expect_invalid(with([&](Settings& s) { s.protocol.step = nan; }), "protocol.step", "nan");
  // A wall displacement may be larger than 0.2.
  EXPECT_TRUE(with([](Settings& s) {
                s.protocol.step_unit = StepUnit::WallDisplacement;
                s.protocol.step = 0.5;
              }).validate().empty());
  expect_invalid(with([](Settings& s) { s.protocol.nu_start = 0; }), "protocol.nu_start", "0");
  expect_invalid(with([](Settings& s) { s.protocol.nu_end = 1; }), "protocol.nu_end", "1");
  expect_invalid(with([](Settings& s) { s.protocol.nu_start = 0.95; }), "protocol.nu_start", "0.95");
  EXPECT_TRUE(with([](Settings& s) { s.protocol.nu_start = s.protocol.nu_end; }).validate().empty());
  expect_invalid(with([](Settings& s) { s.protocol.relaxation_threshold = 0; }), "protocol.relaxation_threshold",
                 "0");
  expect_invalid(with([](Settings& s) { s.protocol.max_relax_steps = 0; }), "protocol.max_relax_steps", "0");
}

TEST(SettingsValidate, PeriodicBoxNeedsStepsInNu) {
  Settings s;
  s.box.boundary = Boundary::Periodic;
  EXPECT_TRUE(s.validate().empty());
  s.protocol.step_unit = StepUnit::WallDisplacement;
  const auto p = s.validate();
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("protocol.step_unit = \"displacement\""), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("set protocol.step_unit = \"nu\""), std::string::npos) << p[0];
}

TEST(SettingsValidate, BoxMustExceedTwiceTheInteractionRange) {
  Settings s;
  s.box.width = 2.9608;  // exactly 2 * (2 * 0.7402): not enough
  auto p = s.validate();
  EXPECT_TRUE(contains(p, "box.width = 2.9608")) << (p.empty() ? "" : p[0]);
  EXPECT_TRUE(contains(p, "set box.width above 2.9608"));
  s.box.width = 2.961;
  EXPECT_TRUE(s.validate().empty());
  // Periodic box, same rule.
  s.box.boundary = Boundary::Periodic;
  s.box.width = 2.0;
  EXPECT_TRUE(contains(s.validate(), "box.width = 2"));
  // Wall particles bigger than the grains set the range with walls.
  Settings w;
  w.box.wall_radius = 1.0;
  w.box.wall_spacing = 2.0;
  w.box.width = 3.0;  // > 2.9608 but not > 2 * (0.7402 + 1)
  EXPECT_TRUE(contains(w.validate(), "grains.radii.max + box.wall_radius"));
}

TEST(SettingsValidate, RoughWallsNeedWidthAtLeastTheWallSpacing) {
  Settings s;
  s.grains.radii = {0.1, 0.0, 0.1, 0.1, 1};
  s.box.wall_radius = 0.1;
  s.box.wall_spacing = 0.2;
  s.box.width = 0.5;
  EXPECT_TRUE(s.validate().empty());
  s.box.wall_spacing = 0.35;  // gap 0.15 < 0.2: grains cannot pass
  s.box.width = 0.3;
  EXPECT_TRUE(contains(s.validate(), ">= box.wall_spacing = 0.35"));
}

TEST(SettingsValidate, WallWithGapsWiderThanTheSmallestGrainIsRefused) {
  Settings s;
  s.box.wall_spacing = 2.0;  // gaps of 1.0 between wall particles of radius 0.5
  EXPECT_TRUE(contains(s.validate(), "box.wall_spacing = 2"));
}

// Issue 31, items 9 and 10: tiny values that ran and failed later, blaming dt or
// max_relax_steps, are refused naming their key.
TEST(SettingsValidate, WallRowsFarDenserThanTheirParticlesAndForceFloorsBelowRoundOffAreRefused) {
  Settings s;
  s.box.wall_spacing = 1e-3;  // the seed diverged with it
  EXPECT_TRUE(contains(s.validate(), "box.wall_spacing = 0.001: must be >= box.wall_radius / 10 = 0.05"));
  s.box.wall_spacing = 0.05;
  EXPECT_TRUE(s.validate().empty());
  s.box.boundary = Boundary::Periodic;  // no walls: the spacing would change nothing
  s.box.wall_spacing = 1e-300;
  EXPECT_TRUE(contains(s.validate(), "box.wall_spacing = 1e-300: a periodic box"));
  Settings f;
  f.protocol.force_floor = 1e-300;
  EXPECT_TRUE(contains(f.validate(), "protocol.force_floor = 1e-300: must be at least 1e-14"));
  f.protocol.force_floor = 1e-14;
  EXPECT_TRUE(f.validate().empty());
}

TEST(SettingsValidate, ReportsEveryProblemNotJustTheFirst) {
  Settings s;
  s.box.width = -1;
  s.grains.count = 0;
  s.contact.k_n = std::numeric_limits<double>::quiet_NaN();
  s.time.dt_fraction = 2;
  s.protocol.max_relax_steps = -5;
  const auto p = s.validate();
  EXPECT_EQ(p.size(), 5u);
  for (const char* key : {"box.width = -1", "grains.count = 0", "contact.k_n = nan", "time.dt_fraction = 2",
                          "protocol.max_relax_steps = -5"})
    EXPECT_TRUE(contains(p, key)) << key;
}

// The own rules run in an order kept from before they came from the specs: a
// scene with several problems lists them as it always did.
TEST(SettingsValidate, ProblemsComeInTheirLongStandingOrder) {
  Settings s;
  s.grains.placement_packing = 0.9;
  s.grains.radii.sd = -1;
  s.engine.threads = 0;
  s.output.trajectory_every = -1;
  s.protocol.force_tolerance = 2;
  s.protocol.fire.f_inc = 3;
  s.box.width = 1;
  const auto p = s.validate();
  std::vector<std::string> keys;
  for (const auto& m : p) keys.push_back(m.substr(0, m.find(' ')));
  EXPECT_EQ(keys, (std::vector<std::string>{"grains.radii.sd", "grains.placement_packing", "engine.threads",
                                            "output.trajectory_every", "protocol.force_tolerance",
                                            "protocol.fire.f_inc", "box.width"}));
}

// A wall key set in a periodic box would be ignored: refused by name. Its
// default (the periodic preset writes them all) and walls are fine.
TEST(SettingsValidate, WallKeysOtherThanTheirDefaultAreRefusedInAPeriodicBox) {
  Settings s;
  s.box.boundary = Boundary::Periodic;
  s.protocol.step_unit = StepUnit::PackingFraction;
  EXPECT_TRUE(s.validate().empty());
  Settings margin = s;
  margin.box.bulk_margin = 3.0;
  expect_invalid(margin, "box.bulk_margin", "3");
  EXPECT_TRUE(contains(margin.validate(), "has no walls"));
  Settings mass = s;
  mass.box.wall_mass = 2.0;
  expect_invalid(mass, "box.wall_mass", "2");
  Settings spacing = s;
  spacing.box.wall_spacing = 0.9;
  expect_invalid(spacing, "box.wall_spacing", "0.9");
  Settings walls = margin;
  walls.box.boundary = Boundary::RoughWalls;
  EXPECT_FALSE(contains(walls.validate(), "has no walls"));
}
