// The extended XYZ reader (extxyz_reader.hpp): the frames the trajectory writer
// makes read back bit for bit (periodic and walled), and what it must refuse.
#include <gtest/gtest.h>

#include <string>

#include "granular/error.hpp"
#include "granular/extxyz_reader.hpp"
#include "granular/trajectory_frame.hpp"
#include "mechanics_fixtures.hpp"
#include "trajectory_formats.hpp"

namespace {

using namespace granular;

std::string frame_text(const World& w) {
  std::string out;
  append_extxyz(out, make_trajectory_frame(w, true));
  return out;
}

void expect_same(const World& w, const ExtXyzFrame& f) {
  const State& a = w.state();
  const State& b = f.state;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.n_free, b.n_free);
  for (int i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.x[i], b.x[i]) << i;
    EXPECT_EQ(a.y[i], b.y[i]) << i;
    EXPECT_EQ(a.radius[i], b.radius[i]) << i;
    EXPECT_EQ(a.mass[i], b.mass[i]) << i;
    EXPECT_EQ(a.vx[i], b.vx[i]) << i;
    EXPECT_EQ(a.kind[i], b.kind[i]) << i;
  }
  EXPECT_EQ(f.box.periodic_y, w.box().periodic_y);
  EXPECT_EQ(f.box.width, w.box().width);
  EXPECT_TRUE(f.relaxed);
  EXPECT_TRUE(f.has_mass);
  EXPECT_EQ(f.law.k_n, w.settings().law.k_n);
  EXPECT_EQ(f.law.gamma_n, w.settings().law.gamma_n);
}

TEST(ExtXyzReader, PeriodicFrameReadsBackBitForBit) {
  const World w = test::packing_at("periodic", 80, 0.86, 1e-3);
  const ExtXyzFrame f = parse_extxyz_frame(frame_text(w), "p.xyz");
  expect_same(w, f);
  EXPECT_EQ(f.box.height, w.box().height);
}

TEST(ExtXyzReader, WalledFrameReadsBackBitForBit) {
  const World w = test::packing_at("seed", 80, 0.84, 1e-3);
  const ExtXyzFrame f = parse_extxyz_frame(frame_text(w), "w.xyz");
  expect_same(w, f);
  EXPECT_EQ(f.box.y_bottom, w.box().y_bottom);
  EXPECT_EQ(f.box.y_top, w.box().y_top);
  EXPECT_EQ(f.box.wall_radius, w.box().wall_radius);
}

std::string error_of(const std::string& text) {
  try {
    parse_extxyz_frame(text, "bad.xyz");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    return e.what();
  }
  return "";
}

TEST(ExtXyzReader, RefusesWhatIsNotOneRectangularFrame) {
  const World w = test::packing_at("periodic", 20, 0.80, 1e-3);
  const std::string good = frame_text(w);
  EXPECT_NE(error_of("x,y,radius\n1,1,0.5\n").find("configuration CSV, which has no cell"), std::string::npos);
  EXPECT_NE(error_of(good + good).find("more than one frame"), std::string::npos);
  std::string no_cell = good;
  no_cell.replace(no_cell.find("Lattice="), 8, "Lattic_=");
  EXPECT_NE(error_of(no_cell).find("has no cell"), std::string::npos);
  std::string tilted = good;
  tilted.replace(tilted.find(" 0 0 0 "), 7, " 0.5 0 0 ");
  EXPECT_NE(error_of(tilted).find("not a rectangle"), std::string::npos);
  std::string no_radius = good;
  no_radius.replace(no_radius.find(":radius:"), 8, ":radiux:");
  EXPECT_NE(error_of(no_radius).find("no radius:R:1 column"), std::string::npos);
  std::string short_count = good;
  short_count.replace(0, short_count.find('\n'), "999");
  EXPECT_NE(error_of(short_count).find("says 999 particles"), std::string::npos);
}

TEST(ExtXyzReader, RefusesColumnsAndCellsTheEngineCannotUse) {
  const std::string head = "1\nLattice=\"4 0 0 0 4 0 0 0 1\" pbc=\"T T F\" Properties=";
  // velo with one component would read past the line (or take the next column).
  EXPECT_NE(error_of(head + "pos:R:2:radius:R:1:velo:R:1\n1 1 0.5 0\n").find("velo must have 2 or 3"), std::string::npos);
  EXPECT_NE(error_of(head + "pos:R:2:radius:R:2\n1 1 0.5 0.5\n").find("radius must have one component"), std::string::npos);
  EXPECT_NE(error_of("1\nLattice=\"1.8 0 0 0 1.8 0 0 0 1\" pbc=\"T T F\" Properties=pos:R:2:radius:R:1\n1 1 0.5\n")
                .find("too small for its largest grain"), std::string::npos);
  EXPECT_NE(error_of("1\nLattice=\"1e5 0 0 0 1e5 0 0 0 1\" pbc=\"T T F\" Properties=pos:R:2:radius:R:1\n1 1 0.5\n")
                .find("not a packing"), std::string::npos);
  EXPECT_EQ(error_of(head + "pos:R:2:radius:R:1\n1 1 0.5\n"), "");  // the smallest frame that is fine
  EXPECT_NE(error_of("1\nLattice=\"4 0 0 0 4 0 0 0 1\" pbc=\"T F T\" Properties=pos:R:2:radius:R:1\n1 1 0.5\n")
                .find("pbc must be"), std::string::npos);
  EXPECT_NE(error_of("1\nLattice=\"4 0 0 0 4 0 0 0 1\" pbc=\"T F F\" Properties=pos:R:2:radius:R:1\n1 1 0.5\n")
                .find("walls are missing"), std::string::npos);
  EXPECT_NE(error_of(head.substr(0, head.size() - 11) + "k_n=0 Properties=pos:R:2:radius:R:1\n1 1 0.5\n").find("k_n = 0 must be > 0"),
            std::string::npos);
}

TEST(ExtXyzReader, ReadsTypesAndAPlainFrame) {
  // Walls by LAMMPS's types (1 free, 2 bottom, 3 top), no velocities, no masses.
  const std::string text =
      "5\nLattice=\"4 0 0 0 4 0 0 0 1\" Origin=\"0 -0.5 0\" pbc=\"T F F\" Properties=type:I:1:pos:R:3:radius:R:1\n"
      "2 1 0 0 0.5\n2 3 0 0 0.5\n1 2 1.5 0 0.4\n3 1 3 0 0.5\n3 3 3 0 0.5\n";
  const ExtXyzFrame f = parse_extxyz_frame(text, "types.xyz");
  EXPECT_EQ(f.state.n_free, 1);
  EXPECT_EQ(f.state.radius[0], 0.4);
  EXPECT_FALSE(f.box.periodic_y);
  EXPECT_EQ(f.box.y_bottom, 0.0);
  EXPECT_EQ(f.box.y_top, 3.0);
  EXPECT_FALSE(f.has_mass);
  EXPECT_FALSE(f.has_velocity);
  EXPECT_EQ(f.state.kind[1], GrainKind::Bottom);
  EXPECT_EQ(f.state.kind[4], GrainKind::Top);
}

}  // namespace
