// Configurations as CSV: bit-exact round trips, column handling, and every error.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include "granular/configuration.hpp"
#include "granular/error.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {

ConfigurationFile parse(const std::string& text, const std::string& name = "pack.csv") {
  std::istringstream in(text);
  return parse_configuration(in, name);
}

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

// parse(text) must throw ErrorKind::Input naming every one of `needles`.
void expect_csv_error(const std::string& text, const std::vector<std::string>& needles) {
  const auto e = error_of([&] { parse(text, "bad.csv"); });
  ASSERT_TRUE(e.has_value()) << text;
  EXPECT_EQ(e->kind(), ErrorKind::Input);
  EXPECT_EQ(e->exit_code(), 3);
  const std::string what = e->what();
  for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "missing '" << n << "' in:\n" << what;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(const Eigen::ArrayXd& a, const Eigen::ArrayXd& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

// Free grains first, then bottom and top wall particles, with awkward numbers.
State awkward_state() {
  State s;
  s.resize(6);
  s.n_free = 3;
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double vals[6][6] = {
      {0.1, 1.0 / 3.0, 0.2241, -0.0, 1e-300, 1.0},
      {M_PI, std::nextafter(1.0, 2.0), 0.7402, 123456.789, -tiny, (0.6 / 0.5) * (0.6 / 0.5)},
      {9.999999999999999e299, 2.5e-8, 0.5, 0.0, 0.0, 0.20088484},
      {0.0, 0.0, 0.5, 0.0, 0.0, 1.0},
      {1.0, 0.0, 0.5, 0.0, 0.0, 1.0},
      {0.5, 17.123456789012345, 0.5, 0.0, 0.0, 1.0},
  };
  for (int i = 0; i < 6; ++i) {
    s.x[i] = vals[i][0];
    s.y[i] = vals[i][1];
    s.radius[i] = vals[i][2];
    s.vx[i] = vals[i][3];
    s.vy[i] = vals[i][4];
    s.mass[i] = vals[i][5];
    s.inv_mass[i] = 1.0 / vals[i][5];
  }
  s.kind = {GrainKind::Free, GrainKind::Free, GrainKind::Free, GrainKind::Bottom, GrainKind::Bottom, GrainKind::Top};
  return s;
}

void expect_state_bits(const State& a, const State& b) {
  EXPECT_EQ(a.n_free, b.n_free);
  expect_same_bits(a.x, b.x, "x");
  expect_same_bits(a.y, b.y, "y");
  expect_same_bits(a.radius, b.radius, "radius");
  expect_same_bits(a.vx, b.vx, "vx");
  expect_same_bits(a.vy, b.vy, "vy");
  expect_same_bits(a.mass, b.mass, "mass");
  expect_same_bits(a.inv_mass, b.inv_mass, "inv_mass");
  EXPECT_EQ(a.kind, b.kind);
}

}  // namespace

// ------------------------------------------------------------------ round trips

TEST(ConfigRoundTrip, StreamIsBitExact) {
  const State s = awkward_state();
  std::ostringstream out;
  write_configuration(out, s);
  EXPECT_EQ(out.str().substr(0, out.str().find('\n')), "x,y,radius,vx,vy,mass,kind");
  const ConfigurationFile back = parse(out.str());
  EXPECT_TRUE(back.has_velocity);
  EXPECT_TRUE(back.has_mass);
  EXPECT_TRUE(back.has_kind);
  expect_state_bits(back.state, s);
  // -0.0 kept its sign.
  EXPECT_TRUE(std::signbit(back.state.vx[0]));
  // Forces are not part of a configuration.
  EXPECT_TRUE((back.state.fx == 0.0).all());
  EXPECT_TRUE((back.state.fy == 0.0).all());
}

TEST(ConfigRoundTrip, FileIsBitExactAndRewritesIdentically) {
  const fs::path dir = fs::temp_directory_path() / ("granular_config_" + std::to_string(std::random_device{}()));
  fs::create_directories(dir);
  const std::string path = (dir / "state.csv").string();
  const State s = awkward_state();
  write_configuration(path, s);
  const ConfigurationFile back = read_configuration(path);
  expect_state_bits(back.state, s);
  std::ostringstream a, b;
  write_configuration(a, s);
  write_configuration(b, back.state);
  EXPECT_EQ(a.str(), b.str());
  fs::remove_all(dir);
}

TEST(ConfigRoundTrip, RandomValuesAreBitExact) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  State s;
  s.resize(500);
  s.n_free = 500;
  for (int i = 0; i < 500; ++i) {
    s.x[i] = u(rng);
    s.y[i] = u(rng) * 1e-200;
    s.radius[i] = std::abs(u(rng)) + 1e-3;
    s.vx[i] = u(rng) * 1e200;
    s.vy[i] = u(rng);
    s.mass[i] = std::abs(u(rng)) + 1e-3;
    s.inv_mass[i] = 1.0 / s.mass[i];
  }
  std::ostringstream out;
  write_configuration(out, s);
  expect_state_bits(parse(out.str()).state, s);
}

TEST(ConfigWrite, UnwritablePathIsAnOutputError) {
  const auto e = error_of([] { write_configuration("/no/such/folder/state.csv", awkward_state()); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Output);
  EXPECT_EQ(e->exit_code(), 4);
  EXPECT_NE(std::string(e->what()).find("/no/such/folder/state.csv"), std::string::npos);
}

// ------------------------------------------------------------------ columns and rows

TEST(ConfigRead, RequiredColumnsOnly) {
  const auto c = parse("x,y,radius\n1,2,0.5\n3,4,0.25\n");
  EXPECT_FALSE(c.has_velocity);
  EXPECT_FALSE(c.has_mass);
  EXPECT_FALSE(c.has_kind);
  ASSERT_EQ(c.state.size(), 2);
  EXPECT_EQ(c.state.n_free, 2);
  EXPECT_EQ(c.state.x[1], 3.0);
  EXPECT_EQ(c.state.y[1], 4.0);
  EXPECT_EQ(c.state.radius[1], 0.25);
  // No mass column: mass and inv_mass stay 0 for the caller's mass rule.
  EXPECT_TRUE((c.state.mass == 0.0).all());
  EXPECT_TRUE((c.state.inv_mass == 0.0).all());
  EXPECT_TRUE((c.state.vx == 0.0).all());
  EXPECT_EQ(c.state.kind, (std::vector<GrainKind>{GrainKind::Free, GrainKind::Free}));
}

TEST(ConfigRead, AnyColumnOrderCommentsBlankLinesCrlfAndSpaces) {
  const std::string text =
      "# written by hand\r\n"
      "\r\n"
      " kind , mass, radius ,y,x, vy ,vx\r\n"
      "free, 2, 0.5, 1.5, 0.25, -1, +3\r\n"
      "   # a comment between rows\r\n"
      "\r\n"
      "TOP,1,0.5,9,0,0,0\r\n";
  const auto c = parse(text);
  EXPECT_TRUE(c.has_velocity);
  EXPECT_TRUE(c.has_mass);
  EXPECT_TRUE(c.has_kind);
  ASSERT_EQ(c.state.size(), 2);
  EXPECT_EQ(c.state.n_free, 1);
  EXPECT_EQ(c.state.x[0], 0.25);
  EXPECT_EQ(c.state.y[0], 1.5);
  EXPECT_EQ(c.state.radius[0], 0.5);
  EXPECT_EQ(c.state.vx[0], 3.0);
  EXPECT_EQ(c.state.vy[0], -1.0);
  EXPECT_EQ(c.state.mass[0], 2.0);
  EXPECT_EQ(c.state.inv_mass[0], 0.5);
  EXPECT_EQ(c.state.kind[1], GrainKind::Top);
  EXPECT_EQ(c.state.y[1], 9.0);
}

TEST(ConfigRead, OneVelocityColumnSetsHasVelocity) {
  const auto c = parse("x,y,radius,vy\n0,0,0.5,2\n");
  EXPECT_TRUE(c.has_velocity);
  EXPECT_EQ(c.state.vx[0], 0.0);
  EXPECT_EQ(c.state.vy[0], 2.0);
}

TEST(ConfigRead, WallRowsMoveAfterFreeRowsInTheirOrder) {
  const auto c = parse(
      "x,y,radius,kind\n"
      "0,0,0.5,bottom\n"   // wall 1
      "1,1,0.3,free\n"     // free 1
      "2,9,0.5,top\n"      // wall 2
      "3,1,0.4,free\n"     // free 2
      "4,0,0.5,bottom\n"   // wall 3
      "5,1,0.6,free\n");   // free 3
  ASSERT_EQ(c.state.size(), 6);
  EXPECT_EQ(c.state.n_free, 3);
  const double xs[] = {1, 3, 5, 0, 2, 4};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(c.state.x[i], xs[i]) << i;
  EXPECT_EQ(c.state.kind, (std::vector<GrainKind>{GrainKind::Free, GrainKind::Free, GrainKind::Free,
                                                  GrainKind::Bottom, GrainKind::Top, GrainKind::Bottom}));
  EXPECT_EQ(c.state.radius[0], 0.3);
  EXPECT_EQ(c.state.radius[2], 0.6);
}

TEST(ConfigRead, FixtureFile) {
  const auto c = read_configuration(std::string(GRANULAR_TEST_DATA) + "/config_small.csv");
  EXPECT_EQ(c.state.size(), 5);
  EXPECT_EQ(c.state.n_free, 3);
  EXPECT_EQ(c.state.x[0], 2.0);
  EXPECT_EQ(c.state.kind[3], GrainKind::Bottom);
  EXPECT_EQ(c.state.kind[4], GrainKind::Top);
}

// ------------------------------------------------------------------ errors

TEST(ConfigErrors, MissingFileOrFolderIsAnInputError) {
  auto e = error_of([] { read_configuration("/no/such/folder/pack.csv"); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Input);
  EXPECT_NE(std::string(e->what()).find("/no/such/folder/pack.csv"), std::string::npos);
  e = error_of([] { read_configuration(GRANULAR_TEST_DATA); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind(), ErrorKind::Input);
  EXPECT_NE(std::string(e->what()).find("folder"), std::string::npos);
}

TEST(ConfigErrors, MissingHeader) {
  expect_csv_error("", {"bad.csv", "missing header row"});
  expect_csv_error("# only a comment\n\n", {"bad.csv", "missing header row"});
  expect_csv_error("1,2,0.5\n3,4,0.5\n", {"bad.csv:1:", "missing header row", "'1'", "x,y,radius"});
}

TEST(ConfigErrors, MissingRequiredColumn) {
  expect_csv_error("x,y,vx\n1,2,3\n", {"bad.csv:1:", "missing required column 'radius'"});
  expect_csv_error("# c\nradius\n0.5\n", {"bad.csv:2:", "'x'", "'y'"});
}

TEST(ConfigErrors, UnknownColumnSuggestsTheClosest) {
  expect_csv_error("x,y,radus\n1,2,0.5\n", {"bad.csv:1:", "column 3", "unknown column 'radus'", "did you mean radius?"});
  expect_csv_error("x,y,radius,\n1,2,0.5,\n", {"column 4", "unknown column ''"});
}

TEST(ConfigErrors, DuplicateColumn) {
  expect_csv_error("x,y,radius,x\n1,2,0.5,1\n", {"bad.csv:1:", "column 4", "duplicate column 'x'", "column 1"});
}

TEST(ConfigErrors, TooFewOrTooManyFields) {
  expect_csv_error("x,y,radius\n1,2,0.5\n3,4\n", {"bad.csv:3:", "2 fields, too few", "header has 3", "truncated"});
  expect_csv_error("x,y,radius\n1,2,0.5,7\n", {"bad.csv:2:", "4 fields, too many"});
}

TEST(ConfigErrors, NotANumber) {
  expect_csv_error("x,y,radius\n1,abc,0.5\n", {"bad.csv:2:", "column 2 (y)", "'abc'", "not a number"});
  expect_csv_error("x,y,radius\n1,,0.5\n", {"bad.csv:2:", "column 2 (y)", "empty value"});
  expect_csv_error("x,y,radius\n1,2 3,0.5\n", {"column 2 (y)", "'2 3'"});
  expect_csv_error("x,y,radius\n0x10,2,0.5\n", {"column 1 (x)", "'0x10'"});
}

TEST(ConfigErrors, NotFinite) {
  expect_csv_error("x,y,radius\nnan,2,0.5\n", {"bad.csv:2:", "column 1 (x)", "'nan'", "not a finite number"});
  expect_csv_error("x,y,radius,vx\n1,2,0.5,-inf\n", {"column 4 (vx)", "'-inf'", "not a finite number"});
  expect_csv_error("x,y,radius\n1,1e999,0.5\n", {"column 2 (y)", "'1e999'", "not a finite number"});
}

TEST(ConfigErrors, RadiusAndMassMustBePositive) {
  expect_csv_error("x,y,radius\n1,2,0\n", {"bad.csv:2:", "column 3 (radius)", "'0'", "must be > 0"});
  expect_csv_error("x,y,radius\n1,2,-0.5\n", {"column 3 (radius)", "'-0.5'"});
  expect_csv_error("x,y,radius,mass\n1,2,0.5,-1\n", {"bad.csv:2:", "column 4 (mass)", "'-1'", "must be > 0"});
  expect_csv_error("x,y,radius,mass\n1,2,0.5,0\n", {"column 4 (mass)", "'0'"});
}

TEST(ConfigErrors, UnknownKind) {
  expect_csv_error("x,y,radius,kind\n1,2,0.5,wall\n",
                   {"bad.csv:2:", "column 4 (kind)", "unknown kind 'wall'", "free, bottom, top"});
}

TEST(ConfigErrors, NoFreeGrains) {
  expect_csv_error("x,y,radius,kind\n1,2,0.5,bottom\n1,9,0.5,top\n", {"bad.csv", "no free grains"});
  expect_csv_error("x,y,radius\n", {"bad.csv", "no particles"});
}

TEST(ConfigErrors, SeveralProblemsAtOnceAndACap) {
  const auto e = error_of([] { parse("x,y,radius\n1,a,0.5\n1,2\n1,2,-1\n", "bad.csv"); });
  ASSERT_TRUE(e);
  const std::string what = e->what();
  EXPECT_NE(what.find("bad.csv:2:"), std::string::npos) << what;
  EXPECT_NE(what.find("bad.csv:3:"), std::string::npos) << what;
  EXPECT_NE(what.find("bad.csv:4:"), std::string::npos) << what;

  std::string many = "x,y,radius\n";
  for (int i = 0; i < 100; ++i) many += "1,2,oops\n";
  const auto m = error_of([&] { parse(many, "bad.csv"); });
  ASSERT_TRUE(m);
  EXPECT_NE(std::string(m->what()).find("and 80 more problems"), std::string::npos);
}

TEST(ConfigErrors, NeverCrashesOnMangledInput) {
  std::ostringstream out;
  write_configuration(out, awkward_state());
  const std::string base = out.str();
  const std::string alphabet = ",\n#.e-+0123456789xyzabc \r\x01\xff";
  std::mt19937 rng(99);
  int ok = 0, refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text = base;
    for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k) {
      const std::size_t pos = rng() % (text.size() + 1);
      switch (rng() % 3) {
        case 0: if (pos < text.size()) text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: if (pos < text.size()) text.erase(pos, 1 + rng() % 10); break;
        default: text.insert(pos, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    try {
      const auto c = parse(text);
      EXPECT_GE(c.state.n_free, 1);
      EXPECT_TRUE((c.state.radius > 0).all());
      ++ok;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
      ++refused;
    }
  }
  EXPECT_EQ(ok + refused, 2000);
  EXPECT_GT(refused, 0);
}
