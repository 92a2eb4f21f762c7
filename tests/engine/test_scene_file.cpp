// Scene files (TOML <-> Settings) and --set overrides (Settings::validate: test_settings.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"
#include "granular/settings.hpp"
#include "granular/toml_guard.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {

// Every field, compared exactly (Settings has no operator==).
void expect_settings_eq(const Settings& a, const Settings& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.box.boundary, b.box.boundary);
  EXPECT_EQ(a.box.width, b.box.width);
  EXPECT_EQ(a.box.wall_spacing, b.box.wall_spacing);
  EXPECT_EQ(a.box.wall_radius, b.box.wall_radius);
  EXPECT_EQ(a.box.wall_mass, b.box.wall_mass);
  EXPECT_EQ(a.box.bulk_margin, b.box.bulk_margin);
  EXPECT_EQ(a.box.aspect, b.box.aspect);
  EXPECT_EQ(a.grains.count, b.grains.count);
  EXPECT_EQ(a.grains.initial_configuration, b.grains.initial_configuration);
  EXPECT_EQ(a.grains.mass_rule, b.grains.mass_rule);
  EXPECT_EQ(a.grains.placement_packing, b.grains.placement_packing);
  EXPECT_EQ(a.grains.radii.mean, b.grains.radii.mean);
  EXPECT_EQ(a.grains.radii.sd, b.grains.radii.sd);
  EXPECT_EQ(a.grains.radii.min, b.grains.radii.min);
  EXPECT_EQ(a.grains.radii.max, b.grains.radii.max);
  EXPECT_EQ(a.grains.radii.seed, b.grains.radii.seed);
  EXPECT_EQ(a.contact.k_n, b.contact.k_n);
  EXPECT_EQ(a.contact.gamma_n, b.contact.gamma_n);
  EXPECT_EQ(a.contact.non_attractive, b.contact.non_attractive);
  EXPECT_EQ(a.time.dt, b.time.dt);
  EXPECT_EQ(a.time.dt_fraction, b.time.dt_fraction);
  EXPECT_EQ(a.time.damping_velocity, b.time.damping_velocity);
  EXPECT_EQ(a.time.contact_onset, b.time.contact_onset);
  EXPECT_EQ(a.protocol.mode, b.protocol.mode);
  EXPECT_EQ(a.protocol.step_unit, b.protocol.step_unit);
  EXPECT_EQ(a.protocol.step, b.protocol.step);
  EXPECT_EQ(a.protocol.nu_start, b.protocol.nu_start);
  EXPECT_EQ(a.protocol.nu_end, b.protocol.nu_end);
  EXPECT_EQ(a.protocol.relaxation_threshold, b.protocol.relaxation_threshold);
  EXPECT_EQ(a.protocol.max_relax_steps, b.protocol.max_relax_steps);
  EXPECT_EQ(a.protocol.relaxation, b.protocol.relaxation);
  EXPECT_EQ(a.protocol.fire.n_min, b.protocol.fire.n_min);
  EXPECT_EQ(a.protocol.fire.f_inc, b.protocol.fire.f_inc);
  EXPECT_EQ(a.protocol.fire.f_dec, b.protocol.fire.f_dec);
  EXPECT_EQ(a.protocol.fire.alpha_start, b.protocol.fire.alpha_start);
  EXPECT_EQ(a.protocol.fire.f_alpha, b.protocol.fire.f_alpha);
  EXPECT_EQ(a.protocol.fire.dt_max_factor, b.protocol.fire.dt_max_factor);
  EXPECT_EQ(a.protocol.fire.dt_min_factor, b.protocol.fire.dt_min_factor);
  EXPECT_EQ(a.protocol.rest, b.protocol.rest);
  EXPECT_EQ(a.protocol.force_tolerance, b.protocol.force_tolerance);
  EXPECT_EQ(a.protocol.force_floor, b.protocol.force_floor);
  EXPECT_EQ(a.output.csv, b.output.csv);
  EXPECT_EQ(a.output.dump, b.output.dump);
  EXPECT_EQ(a.output.trajectory, b.output.trajectory);
  EXPECT_EQ(a.output.trajectory_format, b.output.trajectory_format);
  EXPECT_EQ(a.output.trajectory_every, b.output.trajectory_every);
  EXPECT_EQ(a.engine.threads, b.engine.threads);
}

// The Error a call throws; fails the test when it throws nothing or something else.
std::optional<Error> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-granular exception: " << e.what();
    return std::nullopt;
  }
  ADD_FAILURE() << "did not throw";
  return std::nullopt;
}

std::optional<Error> scene_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { parse_scene(text, "bad.toml", overrides); });
}

// The Scene error for `text` must name every one of `needles`.
void expect_scene_error(const std::string& text, const std::vector<std::string>& needles,
                        const std::vector<std::string>& overrides = {}) {
  const auto e = scene_error(text, overrides);
  ASSERT_TRUE(e.has_value()) << text;
  EXPECT_EQ(e->kind(), ErrorKind::Scene);
  EXPECT_EQ(e->exit_code(), 2);
  for (const auto& n : needles) EXPECT_NE(std::string(e->what()).find(n), std::string::npos)
      << "missing '" << n << "' in:\n" << e->what();
}

std::size_t line_count(const std::string& s) {
  std::size_t n = s.empty() ? 0 : 1;
  for (char c : s) n += c == '\n';
  return n;
}

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("granular_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(std::random_device{}()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

const char* kBriefLayout = R"(name = "seed"
[box]
boundary = "walls"        # or "periodic"
width = 10.0
wall_spacing = 1.0
wall_radius = 0.5
wall_mass = 1.0
bulk_margin = 2.0
aspect = 1.0
[grains]
count = 100
initial_configuration = ""     # CSV path, relative to the scene file's folder (base_dir)
mass_rule = "area"             # or "seed-linear"
placement_packing = 0.45
[grains.radii]
mean = 0.5
sd = 0.1
min = 0.2241
max = 0.7402
seed = 1
[contact]
k_n = 1.0
gamma_n = 1.0
non_attractive = false
[time]
dt = 0.0                       # absolute; 0 = use dt_fraction
dt_fraction = 0.02             # of the smallest pair's collision time
damping_velocity = "half-step" # or "predicted", "corrected"
[protocol]
mode = "jump"                  # or "affine"
step_unit = "nu"               # or "displacement"
step = 0.01
nu_start = 0.75
nu_end = 0.90
relaxation_threshold = 1e-6
max_relax_steps = 2000000
[output]
csv = "granular.csv"
dump = ""
)";

// Every field away from its default, still valid.
Settings unusual_settings() {
  Settings s;
  s.name = "a \"quoted\" name with \\ backslash, 'apostrophes', # and unicode \xC3\xA9";
  s.box.boundary = Boundary::RoughWalls;  // where the wall keys mean something (periodic_unusual_settings)
  s.box.width = 12.345678901234567;
  s.box.wall_spacing = 0.9;
  s.box.wall_radius = 0.45;
  s.box.wall_mass = 1.25;
  s.box.bulk_margin = 0.0;
  s.grains.count = 1234;
  s.grains.initial_configuration = "packings/start.csv";
  s.grains.mass_rule = MassRule::SeedLinear;
  s.grains.placement_packing = 0.1 + 0.2;
  s.grains.radii.mean = 0.45;
  s.grains.radii.sd = 0.0;
  s.grains.radii.min = 0.3;
  s.grains.radii.max = 0.6;
  s.grains.radii.seed = std::numeric_limits<std::uint64_t>::max();  // above TOML's int64
  s.contact.k_n = 2.5;
  s.contact.gamma_n = 1.5;
  s.contact.non_attractive = true;
  s.time.dt = 1e-3;
  s.time.dt_fraction = 0.01;
  s.time.damping_velocity = DampingVelocity::Corrected;
  s.time.contact_onset = granular::ContactOnset::Crossing;
  s.protocol.mode = CompressionMode::Affine;
  s.protocol.step_unit = StepUnit::PackingFraction;
  s.protocol.step = 0.005;
  s.protocol.nu_start = 0.6;
  s.protocol.nu_end = 0.6;
  s.protocol.relaxation_threshold = 5e-300;
  s.protocol.max_relax_steps = 123456789012LL;
  s.protocol.relaxation = Relaxation::Fire;
  s.protocol.fire.n_min = 3;
  s.protocol.fire.f_inc = 1.0 + 1.0 / 7.0;
  s.protocol.fire.f_dec = 0.25;
  s.protocol.fire.alpha_start = 0.2;
  s.protocol.fire.f_alpha = 0.995;
  s.protocol.fire.dt_max_factor = 7.5;
  s.protocol.fire.dt_min_factor = 0.125;
  s.protocol.rest = RestCriterion::Kinetic;
  s.protocol.force_tolerance = 0.5 + 1.0 / 3.0;
  s.protocol.force_floor = 3e-9;
  s.output.csv = "out/run.csv";
  s.output.dump = "out/final.csv";
  s.output.trajectory = "out/traj";
  s.output.trajectory_format = TrajectoryFormat::Vtk;
  s.output.trajectory_every = 250;
  s.engine.threads = 2;
  return s;
}

}  // namespace

// ------------------------------------------------------------------ defaults, round trip

TEST(SceneFile, EmptyTextGivesDefaults) { expect_settings_eq(parse_scene("", "empty.toml"), Settings{}); }

TEST(SceneFile, DocumentedLayoutWithDefaultValuesGivesDefaults) {
  const Settings s = parse_scene(kBriefLayout, "layout.toml");
  EXPECT_EQ(s.name, "seed");
  Settings expected;
  expected.name = "seed";
  expect_settings_eq(s, expected);
}

TEST(SceneFile, DefaultsRoundTrip) {
  const std::string text = scene_to_toml(Settings{});
  expect_settings_eq(parse_scene(text, "defaults.toml"), Settings{});
}

// The same in a periodic box, whose scene may not set the wall keys.
Settings periodic_unusual_settings() {
  Settings s = unusual_settings();
  const Settings d;
  s.box.boundary = Boundary::Periodic;
  s.box.wall_spacing = d.box.wall_spacing;
  s.box.wall_radius = d.box.wall_radius;
  s.box.wall_mass = d.box.wall_mass;
  s.box.bulk_margin = d.box.bulk_margin;
  return s;
}

TEST(SceneFile, EveryFieldRoundTripsExactly) {
  for (const Settings& s : {unusual_settings(), periodic_unusual_settings()}) {
    ASSERT_TRUE(s.validate().empty());
    const std::string text = scene_to_toml(s);
    const Settings back = parse_scene(text, "round.toml");
    expect_settings_eq(back, s);
    EXPECT_EQ(scene_to_toml(back), text);
    // The seed above 2^63 - 1 went through the decimal-string form.
    EXPECT_NE(text.find("seed = \"18446744073709551615\""), std::string::npos) << text;
  }
}

TEST(SceneFile, WriterEmitsEveryKeyInItsTable) {
  const std::string text = scene_to_toml(Settings{});
  for (const char* table :
       {"[box]", "[grains]", "[grains.radii]", "[contact]", "[time]", "[protocol]", "[protocol.fire]", "[output]", "[engine]"})
    EXPECT_NE(text.find(table), std::string::npos) << table;
  EXPECT_EQ(scene_keys().size(), 48u);
  for (const auto& key : scene_keys()) {
    const auto dot = key.rfind('.');
    const std::string leaf = dot == std::string::npos ? key : key.substr(dot + 1);
    EXPECT_NE(text.find("\n" + leaf + " = "), std::string::npos) << key;
  }
}

TEST(SceneFile, IntegersAreAcceptedForFloatsAndIntegralFloatsForIntegers) {
  const Settings s = parse_scene("[box]\nwidth = 12\n[grains]\ncount = 250.0\n[protocol]\nmax_relax_steps = 1e6\n",
                                 "mixed.toml");
  EXPECT_EQ(s.box.width, 12.0);
  EXPECT_EQ(s.grains.count, 250);
  EXPECT_EQ(s.protocol.max_relax_steps, 1000000);
}

TEST(SceneFile, DottedKeysAndInlineTablesAreTheSameKeys) {
  const Settings s = parse_scene("box.width = 11.0\ncontact = { gamma_n = 1.5 }\n", "dotted.toml");
  EXPECT_EQ(s.box.width, 11.0);
  EXPECT_EQ(s.contact.gamma_n, 1.5);
}

TEST(SceneFile, EnumNames) {
  const Settings s = parse_scene(
      "[box]\nboundary = \"periodic\"\n[grains]\nmass_rule = \"seed-linear\"\n"
      "[time]\ndamping_velocity = \"predicted\"\ncontact_onset = \"crossing\"\n[protocol]\nmode = \"affine\"\n"
      "step_unit = \"nu\"\n",
      "enums.toml");
  EXPECT_EQ(s.box.boundary, Boundary::Periodic);
  EXPECT_EQ(s.grains.mass_rule, MassRule::SeedLinear);
  EXPECT_EQ(s.time.damping_velocity, DampingVelocity::Predicted);
  EXPECT_EQ(s.time.contact_onset, granular::ContactOnset::Crossing);
  EXPECT_EQ(s.protocol.mode, CompressionMode::Affine);
  const Settings d = parse_scene("[protocol]\nstep_unit = \"displacement\"\nstep = 0.5\n", "enums.toml");
  EXPECT_EQ(d.protocol.step_unit, StepUnit::WallDisplacement);
}

// ------------------------------------------------------------------ --set overrides

TEST(SceneOverride, EachValueForm) {
  const Settings s = parse_scene("", "s.toml",
                                 {"box.width=12.5", "box.wall_mass=2", "grains.count=250", "grains.radii.seed=7",
                                  "protocol.max_relax_steps=3e5", "contact.non_attractive=true",
                                  "name=\"my scene\"", "output.csv=run-1.csv", "time.damping_velocity=predicted",
                                  "time.contact_onset=crossing",
                                  "protocol.mode=\"affine\"", "output.dump=2024"});
  EXPECT_EQ(s.box.width, 12.5);
  EXPECT_EQ(s.box.wall_mass, 2.0);
  EXPECT_EQ(s.grains.count, 250);
  EXPECT_EQ(s.grains.radii.seed, 7u);
  EXPECT_EQ(s.protocol.max_relax_steps, 300000);
  EXPECT_TRUE(s.contact.non_attractive);
  EXPECT_EQ(s.name, "my scene");
  EXPECT_EQ(s.output.csv, "run-1.csv");  // not TOML: a bare string
  EXPECT_EQ(s.time.damping_velocity, DampingVelocity::Predicted);
  EXPECT_EQ(s.time.contact_onset, granular::ContactOnset::Crossing);
  EXPECT_EQ(s.protocol.mode, CompressionMode::Affine);
  EXPECT_EQ(s.output.dump, "2024");  // a string key takes the text of a number
}

TEST(SceneOverride, WhitespaceAroundKeyAndValueIsIgnored) {
  const Settings s = parse_scene("", "s.toml", {"  box.width =  11 ", "name = two words"});
  EXPECT_EQ(s.box.width, 11.0);
  EXPECT_EQ(s.name, "two words");
}

TEST(SceneOverride, OverridesWinOverTheFileAndTheLastOneWins) {
  const Settings s = parse_scene("[box]\nwidth = 20.0\n", "s.toml", {"box.width=14", "box.width=15"});
  EXPECT_EQ(s.box.width, 15.0);
}

TEST(SceneOverride, EnumOverrideMakesAnOtherwiseInvalidSceneValid) {
  // The file asks for a periodic box stepped in displacement, which validate()
  // refuses; the override fixes it before validation.
  const std::string text = "[box]\nboundary = \"periodic\"\n[protocol]\nstep_unit = \"displacement\"\n";
  expect_scene_error(text, {"protocol.step_unit", "periodic"});
  const Settings s = parse_scene(text, "s.toml", {"protocol.step_unit=nu"});
  EXPECT_EQ(s.protocol.step_unit, StepUnit::PackingFraction);
}

TEST(SceneOverride, ValueWithAnEqualsSignIsKeptWhole) {
  const Settings s = parse_scene("", "s.toml", {"name=a=b"});
  EXPECT_EQ(s.name, "a=b");
}

TEST(SceneOverride, MalformedOverridesAreSceneErrors) {
  expect_scene_error("", {"--set box.width", "key=value"}, {"box.width"});
  expect_scene_error("", {"--set =3", "empty key"}, {"=3"});
  expect_scene_error("", {"box.widht", "did you mean box.width?"}, {"box.widht=3"});
  expect_scene_error("", {"--set box=3", "box is a table", "box.boundary"}, {"box=3"});
  expect_scene_error("", {"box.width", "\"abc\"", "expected a number"}, {"box.width=abc"});
  expect_scene_error("", {"grains.count", "1.5", "expected an integer"}, {"grains.count=1.5"});
  expect_scene_error("", {"contact.non_attractive", "yes", "boolean"}, {"contact.non_attractive=yes"});
  expect_scene_error("", {"box.boundary", "\"wall\"", "\"walls\"", "\"periodic\""}, {"box.boundary=wall"});
  // An override is one line: a second TOML line in it is refused, shown escaped.
  expect_scene_error("", {"--set box.width=1\\x0abox.aspect = 2", "a line break"}, {"box.width=1\nbox.aspect = 2"});
}

TEST(SceneOverride, OverriddenValuesAreValidated) {
  expect_scene_error("", {"contact.k_n = -1", "positive"}, {"contact.k_n=-1"});
  expect_scene_error("", {"box.width = nan"}, {"box.width=nan"});
  expect_scene_error("", {"time.dt = inf"}, {"time.dt=inf"});
}

// ------------------------------------------------------------------ file errors

TEST(SceneErrors, SyntaxErrorNamesFileLineAndColumn) {
  const auto e = scene_error("name = \"x\"\n[box]\nwidth = = 3\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Scene);
  const std::string what = e->what();
  EXPECT_NE(what.find("bad.toml:3:"), std::string::npos) << what;
  EXPECT_NE(what.find("TOML syntax error"), std::string::npos) << what;
}

TEST(SceneErrors, UnterminatedStringAndDuplicateKeyAreSyntaxErrors) {
  expect_scene_error("name = \"unterminated\n", {"bad.toml:1:", "TOML syntax error"});
  expect_scene_error("[box]\nwidth = 1.0\nwidth = 2.0\n", {"bad.toml:3:", "TOML syntax error"});
}

TEST(SceneErrors, SyntaxErrorStillReportsMalformedOverrides) {
  expect_scene_error("[box\n", {"TOML syntax error", "--set nothing", "key=value"}, {"nothing"});
}

TEST(SceneErrors, UnknownKeySuggestsTheClosest) {
  expect_scene_error("[box]\nwidht = 12.0\n", {"bad.toml:2:", "unknown key box.widht", "did you mean box.width?"});
  expect_scene_error("[grains.radii]\nmaen = 0.5\n", {"grains.radii.maen", "did you mean grains.radii.mean?"});
  // A key in the wrong table is found by its last part.
  expect_scene_error("gamma_n = 1.5\n", {"unknown key gamma_n", "did you mean contact.gamma_n?"});
}

TEST(SceneErrors, UnknownTableSuggestsTheClosest) {
  expect_scene_error("[boxx]\nwidth = 12.0\n", {"unknown table [boxx]", "did you mean [box]?"});
  expect_scene_error("[grains.radius]\nmean = 0.5\n", {"unknown table [grains.radius]", "[grains.radii]"});
}

TEST(SceneErrors, WrongTypesNameKeyExpectedAndGot) {
  expect_scene_error("[box]\nwidth = \"wide\"\n", {"box.width", "expected a number", "string \"wide\""});
  expect_scene_error("[grains]\ncount = 1.5\n", {"grains.count", "expected an integer", "float 1.5"});
  expect_scene_error("[grains]\ncount = \"100\"\n", {"grains.count", "expected an integer", "\"100\""});
  expect_scene_error("[contact]\nnon_attractive = 1\n", {"contact.non_attractive", "boolean", "integer 1"});
  expect_scene_error("name = 3\n", {"name", "expected a string", "integer 3"});
  expect_scene_error("[output]\ncsv = [1, 2]\n", {"output.csv", "expected a string", "an array"});
  expect_scene_error("[time]\ndt = 1979-05-27\n", {"time.dt", "expected a number", "date"});
  expect_scene_error("box = 3\n", {"box", "expected a table", "integer 3"});
  expect_scene_error("[[box]]\nwidth = 1.0\n", {"box", "expected a table", "an array"});
  expect_scene_error("[name]\nx = 1\n", {"name", "expected a string", "a table"});
  expect_scene_error("[box]\nboundary = 1\n", {"box.boundary", "\"walls\" or \"periodic\"", "integer 1"});
}

TEST(SceneErrors, IntegersOutOfTheirRange) {
  expect_scene_error("[grains]\ncount = 99999999999\n", {"grains.count = 99999999999", "out of range", "[1, 10000000]"});
  expect_scene_error("[grains.radii]\nseed = -1\n", {"grains.radii.seed = -1", "[0, 18446744073709551615]"});
  expect_scene_error("[grains.radii]\nseed = \"12x\"\n", {"grains.radii.seed = \"12x\""});
  expect_scene_error("[protocol]\nmax_relax_steps = 1e30\n", {"protocol.max_relax_steps", "out of range"});
  // Beyond 64 bits, where the TOML reader itself gives up: still the key, its value and its range.
  expect_scene_error("[grains]\ncount = 99999999999999999999 # many\n",
                     {":2: grains.count = 99999999999999999999: out of range", "[1, 10000000]"});
  expect_scene_error("", {"grains.count = 99999999999999999999: out of range", "[1, 10000000]"},
                     {"grains.count=99999999999999999999"});
  expect_scene_error("", {"grains.count = -99999999999999999999: out of range"}, {"grains.count=-99999999999999999999"});
}

TEST(SceneErrors, UnknownEnumValuesListTheAllowedOnes) {
  expect_scene_error("[box]\nboundary = \"wall\"\n", {"box.boundary = \"wall\"", "\"walls\" or \"periodic\""});
  expect_scene_error("[grains]\nmass_rule = \"volume\"\n", {"grains.mass_rule = \"volume\"", "\"seed-linear\""});
  expect_scene_error("[time]\ndamping_velocity = \"full\"\n",
                     {"time.damping_velocity = \"full\"", "\"half-step\", \"predicted\" or \"corrected\""});
  expect_scene_error("[time]\ncontact_onset = \"exact\"\n", {"time.contact_onset = \"exact\"", "\"step\" or \"crossing\""});
  expect_scene_error("[protocol]\nmode = \"Jump\"\n", {"protocol.mode = \"Jump\"", "\"jump\" or \"affine\""});
  expect_scene_error("[protocol]\nstep_unit = \"x0\"\n", {"protocol.step_unit = \"x0\"", "\"displacement\""});
}

TEST(SceneErrors, ValidationProblemsComeThroughTheFile) {
  expect_scene_error("[contact]\nk_n = -1\n",
                     {"contact.k_n = -1: must be a positive finite number (the seed uses 1)"});
  expect_scene_error("[box]\nwidth = 2.0\n", {"box.width = 2", "2.9608"});
  expect_scene_error("[protocol]\nnu_start = nan\n", {"protocol.nu_start = nan"});
}

TEST(SceneErrors, EveryProblemIsReportedAtOnceInFileOrder) {
  const std::string text =
      "[box]\n"
      "widht = 12.0\n"            // line 2: unknown key
      "boundary = \"round\"\n"    // line 3: unknown enum
      "[grains]\n"
      "count = \"many\"\n"        // line 5: wrong type
      "[contact]\n"
      "k_n = 0\n"                 // validate
      "gamma_n = -2\n";           // validate
  const auto e = scene_error(text, {"nokey", "protocol.step=0.5"});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Scene);
  const std::string what = e->what();
  EXPECT_EQ(line_count(what), 7u) << what;
  const auto p_widht = what.find("box.widht"), p_round = what.find("\"round\""), p_count = what.find("grains.count");
  ASSERT_NE(p_widht, std::string::npos);
  ASSERT_NE(p_round, std::string::npos);
  ASSERT_NE(p_count, std::string::npos);
  EXPECT_LT(p_widht, p_round);
  EXPECT_LT(p_round, p_count);
  for (const char* n : {"bad.toml:2:", "bad.toml:3:", "bad.toml:5:", "--set nokey", "contact.k_n = 0",
                        "contact.gamma_n = -2", "protocol.step = 0.5"})
    EXPECT_NE(what.find(n), std::string::npos) << n << " in\n" << what;
}

TEST(SceneErrors, NeverCrashesOnMangledInput) {
  // Deterministic mutations of a valid file: every outcome is a Settings or a
  // granular::Error of kind Scene, never another exception or a crash.
  const std::string base = kBriefLayout;
  std::mt19937 rng(12345);
  const std::string alphabet = "=[]\"'.#\n \t0123456789e-+abcxyz{},\\\x01\xff";
  int parsed = 0, refused = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < edits; ++k) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(pos, 1 + rng() % 8); break;
        default: text.insert(pos, 1, alphabet[rng() % alphabet.size()]);
      }
      if (text.empty()) text.push_back('x');
    }
    try {
      parse_scene(text, "fuzz.toml", {"box.width=" + text.substr(0, rng() % 6)});
      ++parsed;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Scene);
      EXPECT_GT(std::string(e.what()).size(), 0u);
      ++refused;
    }
  }
  EXPECT_EQ(parsed + refused, 1500);
  EXPECT_GT(refused, 0);
}

// The TOML reader recurses once per key part without a limit: 40,000 parts
// overflowed the stack (SIGSEGV, nothing printed). The guard refuses such keys by
// line, wherever a key can stand, and nothing that is not a key's dot counts.
std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

void expect_deep_key_refused(const std::string& text, const std::string& where) {
  try {
    parse_scene(text, "deep.toml");
    ADD_FAILURE() << "accepted a key of 40,000 parts at " << where;
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Scene);
    EXPECT_NE(std::string(e.what()).find(where + ": a key of more than 16 parts"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, KeysDeeperThanTheReaderTakesAreRefusedWithTheirLine) {
  const std::string deep = repeat("a.", 40000) + "a";
  expect_deep_key_refused("# a scene\n\n" + deep + " = 1\n", "deep.toml:3");
  expect_deep_key_refused("[" + deep + "]\n", "deep.toml:1");
  expect_deep_key_refused("[[" + deep + "]]\n", "deep.toml:1");
  expect_deep_key_refused("[box]\nx = { " + deep + " = 1 }\n", "deep.toml:2");
  expect_deep_key_refused(repeat("\"a\" . ", 40000) + "a = 1\n", "deep.toml:1");
  expect_deep_key_refused("s = \"\"\"\nline.with.dots\n\"\"\"\n" + repeat("1.", 40000) + "1 = 2\n", "deep.toml:4");
  // Sixteen parts reach the reader (and are an unknown key, not a crash).
  try {
    parse_scene(repeat("a.", 15) + "a = 1\n", "ok.toml");
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("ok.toml:1: unknown"), std::string::npos) << e.what();
  }
}

TEST(SceneErrors, DotsThatAreNotKeyPartsAreNotCounted) {
  const std::string many = repeat("x.", 100);
  std::string floats = "[";
  for (int i = 0; i < 100; ++i) floats += (i ? ", " : "") + std::to_string(i) + ".5";
  floats += "]";
  const std::vector<std::string> texts = {
      "name = \"" + many + "\"\n",
      "name = '" + many + "'\n",
      "# " + many + "\n",
      "name = '''\n" + many + "'''\n",
      "name = \"\"\"" + many + "\\\"" + many + "\"\"\"\n",
      "[box]\nwidth = 12.5 # " + many + "\n",
  };
  for (const std::string& text : texts) {
    EXPECT_FALSE(toml_guard_problem(text, "t.toml")) << text;
    EXPECT_NO_THROW(parse_scene(text, "t.toml")) << text;
  }
  EXPECT_FALSE(toml_guard_problem("v = " + floats + "\nt = 1979-05-27T07:32:00.999Z\n", "t.toml"));
  // Every kind of white space moves the scan on (a form feed once hung it: found by fuzz_scene).
  EXPECT_FALSE(toml_guard_problem("a = 1\f\v\f\n[b]\f\n", "t.toml"));
  EXPECT_FALSE(toml_guard_problem(scene_to_toml(Settings{}), "written.toml"));
  for (const std::string& name : preset_names())
    EXPECT_FALSE(toml_guard_problem(std::string(preset_toml(name)), name)) << name;
}

// Text that is not ASCII is TOML only inside strings and comments; outside them
// toml++ 3.3 reaches undefined behaviour on some of it (UBSan, input `afÑ`).
TEST(SceneErrors, TextThatIsNotAsciiOutsideStringsIsRefusedWithItsLine) {
  try {
    parse_scene("[box]\nwidth = 12\naf\xc3\x91 = 1\n", "u.toml");
    ADD_FAILURE() << "accepted a key that is not ASCII";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("u.toml:3: a character that is not ASCII outside a quoted string"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(parse_scene("name = \"sc\xc3\xa8ne\" # caf\xc3\xa9\n", "u.toml").name, "sc\xc3\xa8ne");
  EXPECT_EQ(parse_scene("", "u.toml", {"name=\xc3\x91"}).name, "\xc3\x91");  // an override's bare text
}

// A line break in the name became a command in the exported LAMMPS script (issue
// 31, item 1): every text key refuses control characters, from a file and --set.
TEST(SceneErrors, ControlCharactersInTextKeysAreRefusedNamingKeyAndValue) {
  for (const char* key : {"name", "grains.initial_configuration", "output.csv", "output.dump", "output.trajectory"}) {
    const std::string k = key;
    const auto dot = k.rfind('.');
    const std::string text = (dot == std::string::npos ? "" : "[" + k.substr(0, dot) + "]\n") +
                             k.substr(dot == std::string::npos ? 0 : dot + 1) + " = \"evil\\nshell touch PWNED\"\n";
    expect_scene_error(text, {"bad.toml:", k + " = \"evil\\nshell touch PWNED\"", "U+000A, a line break at byte 5",
                              "no control character", "remove it"});
  }
  expect_scene_error("name = \"a\\u0000b\"\n", {"name = \"a\\u0000b\"", "U+0000, a NUL byte at byte 2"});
  expect_scene_error("name = \"tab\\there\"\n", {"U+0009, a tab at byte 4"});
  expect_scene_error("name = \"del\\u007f\"\n", {"U+007F, DEL at byte 4"});
  expect_scene_error("name = '''\na\nb'''\n", {"name = \"a\\nb\"", "a line break"});
  // --set: the override shown escaped, never echoed raw to the terminal.
  const auto e = scene_error("", {"name=a\nclear\nb"});
  ASSERT_TRUE(e);
  EXPECT_EQ(e->exit_code(), 2);
  const std::string what = e->what();
  EXPECT_NE(what.find("--set name=a\\x0aclear\\x0ab: U+000A, a line break at byte 7"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  expect_scene_error("", {"--set name=\"a\\x0ab\"", "an override may hold no control character"},
                     {"name=\"a\nb\""});
  // A number followed by a hidden second line.
  expect_scene_error("", {"--set grains.count=5\\x0a# x"}, {"grains.count=5\n# x"});
  expect_scene_error("", {"U+0009, a tab"}, {"output.csv=\tr.csv"});
  // What stays allowed: other bytes, UTF-8 and not.
  EXPECT_EQ(parse_scene("name = \"a 'b' \\\"c\\\" # $ & \\\\ \xc3\xa9\"\n", "ok.toml").name,
            "a 'b' \"c\" # $ & \\ \xc3\xa9");
  EXPECT_EQ(parse_scene("", "ok.toml", {"name=sc\xe8ne"}).name, "sc\xe8ne");
}

TEST(SceneOverride, ValuesTooDeepForTheReaderAreText) {
  // Nested arrays are bounded by the reader itself; a dotted inline-table key is not,
  // so the guard keeps it from the reader and the value is taken as text.
  const Settings s = parse_scene("", "t.toml", {"name={" + repeat("a.", 40000) + "a=1}"});
  EXPECT_EQ(s.name.substr(0, 3), "{a.");
}

// ------------------------------------------------------------------ load_scene

TEST(SceneLoad, MissingFileIsAnInputErrorNamingThePath) {
  const auto e = error_of([] { load_scene("/no/such/folder/scene.toml"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Input);
  EXPECT_EQ(e->exit_code(), 3);
  EXPECT_NE(std::string(e->what()).find("/no/such/folder/scene.toml"), std::string::npos);
}

TEST(SceneLoad, FolderIsAnInputError) {
  TempDir dir;
  const auto e = error_of([&] { load_scene(dir.path().string()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Input);
  EXPECT_NE(std::string(e->what()).find(dir.path().string()), std::string::npos);
}

TEST(SceneLoad, FixtureResolvesItsConfigurationAgainstItsFolder) {
  const std::string data = GRANULAR_TEST_DATA;
  const Settings s = load_scene(data + "/scene_custom.toml");
  EXPECT_EQ(s.name, "fixture");
  EXPECT_EQ(s.box.width, 12.0);
  EXPECT_EQ(s.contact.gamma_n, 1.5);
  EXPECT_EQ(s.grains.initial_configuration, (fs::path(data) / "config_small.csv").lexically_normal().string());
  const ConfigurationFile c = read_configuration(s.grains.initial_configuration);
  EXPECT_EQ(c.state.n_free, 3);
  EXPECT_EQ(c.state.size(), 5);
}

TEST(SceneLoad, AbsoluteConfigurationPathsAndOverridesAreKept) {
  TempDir dir;
  const std::string p1 = dir.write("a.toml", "[grains]\ninitial_configuration = \"/abs/pack.csv\"\n");
  EXPECT_EQ(load_scene(p1).grains.initial_configuration, "/abs/pack.csv");
  const std::string p2 = dir.write("b.toml", "[grains]\ninitial_configuration = \"sub/../pack.csv\"\n");
  EXPECT_EQ(load_scene(p2).grains.initial_configuration, (dir.path() / "pack.csv").string());
  // --set is typed on a command line: relative to the working directory, as given.
  EXPECT_EQ(load_scene(p2, {"grains.initial_configuration=mine.csv"}).grains.initial_configuration, "mine.csv");
}

TEST(SceneLoad, ErrorsFromAFileNameIt) {
  TempDir dir;
  const std::string p = dir.write("bad.toml", "[box]\nwidth = -3\n");
  const auto e = error_of([&] { load_scene(p); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Scene);
  EXPECT_NE(std::string(e->what()).find(p), std::string::npos);
  EXPECT_NE(std::string(e->what()).find("box.width = -3"), std::string::npos);
}

TEST(SceneLoad, WrittenSceneLoadsBack) {
  TempDir dir;
  Settings s = unusual_settings();
  s.grains.initial_configuration = (dir.path() / "pack.csv").string();  // absolute: unchanged by the folder
  const std::string p = dir.write("scene.toml", scene_to_toml(s));
  expect_settings_eq(load_scene(p), s);
}
