// The engine against LAMMPS (granular/lammps_export.hpp): the same dense state,
// stepped K times by both, must give the same positions to 1e-9.
//
// Design note. Each case sweeps a preset until it is dense and jammed, lets the
// next compression start (a wall jump or an affine step puts fresh overlaps
// everywhere, so the springs, the dashpots and the contact changes are all
// active), and hands that state to both codes: the engine as a fresh World with
// DampingVelocity::HalfStep, LAMMPS through the exported data file with a `run K`
// script that dumps positions with %.17g. A fresh World and LAMMPS's run setup both
// start with the forces at the full-step velocity, so the two integrate the same
// equations from the same numbers and differ by round-off alone (summation order,
// LAMMPS's ghost-image arithmetic, 1/m times f against f times 1/m).
//
// LAMMPS is found at configure time (tests/lammps/CMakeLists.txt); without it the
// cases that need it are skipped, not failed.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "granular/experiment.hpp"
#include "granular/lammps_export.hpp"
#include "granular/presets.hpp"
#include "lammps_script_model.hpp"
#include "neighbour_list.hpp"
#include "user_text.hpp"

#ifndef GRANULAR_LMP
#define GRANULAR_LMP ""
#endif
#ifndef GRANULAR_MPIRUN
#define GRANULAR_MPIRUN ""
#endif

namespace {

namespace fs = std::filesystem;
using namespace granular;
using granular::testing::lammps_commands;

constexpr long long kSteps = 2000;
constexpr double kTolerance = 1e-9;

std::string lmp() { return GRANULAR_LMP; }
std::string mpirun() { return GRANULAR_MPIRUN; }

fs::path work_dir(const std::string& name) {
  const fs::path d = fs::path(GRANULAR_LAMMPS_TEST_OUTPUT) / name;
  std::error_code ec;
  fs::remove_all(d, ec);
  fs::create_directories(d);
  return d;
}

// Runs LAMMPS on DIR/in.granular (in DIR); `ranks` > 1 through mpirun. Returns the exit status.
int run_lammps(const fs::path& dir, int ranks = 1) {
  // (Appends, not operator+ chains: GCC 12 warns falsely about those, -Wrestrict.)
  std::string cmd = "cd '";
  cmd.append(dir.string()).append("' && OMP_NUM_THREADS=1 ");
  if (ranks > 1)
    cmd.append("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 '")
        .append(mpirun())
        .append("' -np ")
        .append(std::to_string(ranks))
        .append(" ");
  cmd.append("'").append(lmp()).append("' -in in.granular -log log.lammps -screen none > screen.txt 2>&1");
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// A dense state in motion: the preset swept until the relaxed state at nu_dense is
// recorded, then `extra` steps into the compression that follows.
struct DenseState {
  Settings settings;
  State state;
  Box box;
  WorldSettings world;
  double nu = 0;
  long long contacts = 0;
  double mean_ke = 0;
};

DenseState dense_state(Settings settings, double nu_dense, long long extra) {
  settings.time.damping_velocity = DampingVelocity::HalfStep;
  Experiment e(settings);
  while (!e.done() && (e.rows().empty() || e.rows().back().nu < nu_dense - 1e-9)) e.advance(1);
  EXPECT_FALSE(e.rows().empty());
  e.advance(extra);
  DenseState d;
  d.settings = settings;
  d.state = e.world().state();
  d.box = e.world().box();
  d.world = e.world().settings();
  d.nu = e.nu();
  d.contacts = static_cast<long long>(e.world().contacts().size());
  d.mean_ke = e.world().mean_kinetic_energy();
  return d;
}

struct Agreement {
  double max_position = 0, max_velocity = 0, initial_position = 0;
  int atoms = 0;
  std::string pair_style;
};

// Steps the state K times in the engine and in LAMMPS (`ranks` MPI ranks) and
// compares every particle's position (minimum image) and velocity.
Agreement compare(const DenseState& d, const std::string& name, LammpsPairStyle pair = LammpsPairStyle::GranHooke,
                  int ranks = 1) {
  Agreement a;
  World w(d.state, d.box, d.world);
  for (long long k = 0; k < kSteps; ++k) w.step();

  LammpsExportOptions o;
  o.pair = pair;
  o.run_steps = kSteps;
  o.dump_every = kSteps;
  o.thermo_every = 500;
  const LammpsExport e = export_lammps(d.settings, d.state, d.box, d.world, o);
  a.pair_style = e.pair_style;
  const fs::path dir = work_dir(name);
  write_lammps_export(dir.string(), e);
  const int rc = run_lammps(dir, ranks);
  EXPECT_EQ(rc, 0) << slurp(dir / "screen.txt") << slurp(dir / "log.lammps");
  if (rc != 0) return a;
  const std::vector<LammpsDumpFrame> frames = read_lammps_dump((dir / "dump.granular").string());
  EXPECT_EQ(frames.size(), 2u);
  if (frames.size() != 2) return a;
  const State& s0 = d.state;
  const State& s1 = w.state();
  a.atoms = s1.size();
  auto dist = [&](double dx, double dy) {
    dx = minimum_image(dx, d.box.width);
    if (d.box.periodic_y) dy = minimum_image(dy, d.box.height);
    return std::max(std::abs(dx), std::abs(dy));
  };
  for (int f = 0; f < 2; ++f) {
    const LammpsDumpFrame& fr = frames[f];
    const State& s = f == 0 ? s0 : s1;
    EXPECT_EQ(fr.step, f == 0 ? 0 : kSteps);
    EXPECT_EQ(static_cast<int>(fr.id.size()), s.size());
    for (std::size_t r = 0; r < fr.id.size(); ++r) {
      const int i = static_cast<int>(fr.id[r]) - 1;
      if (i < 0 || i >= s.size()) {
        ADD_FAILURE() << "atom id " << fr.id[r] << " out of range";
        continue;
      }
      const int type = s.kind[i] == GrainKind::Free ? 1 : s.kind[i] == GrainKind::Bottom ? 2 : 3;
      EXPECT_EQ(fr.type[r], type) << "atom " << i + 1;
      const double dp = dist(fr.x[r] - s.x[i], fr.y[r] - s.y[i]);
      const double dv = std::max(std::abs(fr.vx[r] - s.vx[i]), std::abs(fr.vy[r] - s.vy[i]));
      if (f == 0) {
        a.initial_position = std::max(a.initial_position, dp);
      } else {
        a.max_position = std::max(a.max_position, dp);
        a.max_velocity = std::max(a.max_velocity, dv);
      }
    }
  }
  std::printf("[ lammps   ] %s: %d atoms, nu = %.4f, %lld contacts, <E_k> = %.3g, pair_style %s, %d rank(s): "
              "after %lld steps max |dx| = %.3g, max |dv| = %.3g\n",
              name.c_str(), a.atoms, d.nu, d.contacts, d.mean_ke, a.pair_style.c_str(), ranks, kSteps,
              a.max_position, a.max_velocity);
  ::testing::Test::RecordProperty("max_position_difference", std::to_string(a.max_position));
  return a;
}

#define REQUIRE_LAMMPS() \
  if (lmp().empty()) GTEST_SKIP() << "no lmp found at configure time (apt-get install lammps)"

Settings seed_scene(bool non_attractive) {
  Settings s = load_preset("seed");
  s.contact.non_attractive = non_attractive;
  return s;
}

// ---- masses: LAMMPS's density * 4/3 pi r^3 gives back ours ----

TEST(LammpsExport, DensityGivesTheExactMassOrTheMassFileDoes) {
  const LammpsExport e = export_lammps(load_preset("teaching"));
  EXPECT_EQ(e.atoms, 2100);
  EXPECT_GT(e.exact_density_atoms, e.atoms * 8 / 10);  // ~90% of radii have an exact density
  // Every atom line: its density gives the mass exactly, or it is in the mass file.
  std::istringstream masses(e.masses);
  std::vector<long long> listed;
  for (std::string line; std::getline(masses, line);) {
    if (line.empty() || line[0] == '#') continue;
    long long id = 0;
    double m = 0;
    if (std::sscanf(line.c_str(), "%lld %lf", &id, &m) == 2) listed.push_back(id);
  }
  EXPECT_EQ(static_cast<int>(listed.size()), e.atoms - e.exact_density_atoms);
  const InitialScene scene = build_scene(load_preset("teaching"));
  std::istringstream data(e.data);
  std::string line;
  while (std::getline(data, line) && line.rfind("Atoms", 0) != 0) {
  }
  int rows = 0;
  while (std::getline(data, line) && rows < e.atoms) {
    if (line.empty()) continue;
    long long id = 0;
    int type = 0;
    double diameter = 0, density = 0, x = 0, y = 0, z = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld %d %lf %lf %lf %lf %lf", &id, &type, &diameter, &density, &x, &y, &z),
              7)
        << line;
    const int i = static_cast<int>(id) - 1;
    EXPECT_EQ(diameter, 2.0 * scene.state.radius[i]);
    EXPECT_EQ(x, scene.state.x[i]);
    EXPECT_EQ(y, scene.state.y[i]);
    const bool exact = lammps_sphere_mass(diameter, density) == scene.state.mass[i];
    const bool in_file = std::find(listed.begin(), listed.end(), id) != listed.end();
    EXPECT_NE(exact, in_file) << "atom " << id;
    ++rows;
  }
  EXPECT_EQ(rows, e.atoms);
}

TEST(LammpsExport, MassesInLammpsAreOursBitForBit) {
  REQUIRE_LAMMPS();
  const Settings settings = load_preset("teaching");
  const InitialScene scene = build_scene(settings);
  LammpsExportOptions o;
  o.run_steps = 1;
  LammpsExport e = export_lammps(settings, o);
  e.input += "write_dump all custom masses.dump id type mass x y vx vy modify format float %.17g sort id\n";
  const fs::path dir = work_dir("masses");
  write_lammps_export(dir.string(), e);
  ASSERT_EQ(run_lammps(dir), 0) << slurp(dir / "screen.txt");
  std::ifstream f(dir / "masses.dump");
  std::string line;
  for (int k = 0; k < 9; ++k) std::getline(f, line);  // the header of one frame
  int rows = 0;
  while (std::getline(f, line)) {
    long long id = 0;
    int type = 0;
    double m = 0;
    ASSERT_GE(std::sscanf(line.c_str(), "%lld %d %lf", &id, &type, &m), 3);
    EXPECT_EQ(m, scene.state.mass[id - 1]) << "atom " << id;
    ++rows;
  }
  EXPECT_EQ(rows, scene.state.size());
}

// ---- user text: a name or a command line never becomes a command ----

// Hostile text that a parser would refuse (a checkpoint, a program building
// Settings itself, a file name on the command line may still carry it).
const std::vector<std::string>& hostile_texts() {
  static const std::vector<std::string> t = {
      "evil\nshell touch PWNED\nprint hi",
      "cr\rshell touch PWNED",
      std::string("nul\0shell touch PWNED", 21),
      "continued &",
      "continued &  ",
      "&\nshell touch PWNED",
      "open \"\"\" triple",
      "\"\"\"\"\"\"\"",
      "tab\tand DEL\x7f and \x1b[31m escape",
      "#hash $(v_x) ${k} 'single' \"double\"",
      "sc\xc3\xa8ne and Latin-1 \xe8",
  };
  return t;
}

TEST(LammpsExport, UserTextNeverBecomesACommand) {
  LammpsExportOptions o;
  o.command_line = "granular export-lammps seed out";
  Settings plain = load_preset("seed");
  plain.name = "scene";
  const LammpsExport want = export_lammps(plain, o);
  const std::vector<std::string> want_commands = lammps_commands(want.input);
  ASSERT_GT(want_commands.size(), 50u);
  ASSERT_EQ(want_commands.front(), "units           lj");
  auto after_title = [](const std::string& data) { return data.substr(data.find('\n')); };
  for (const std::string& text : hostile_texts()) {
    SCOPED_TRACE(escape_control_characters(text));
    Settings s = plain;
    s.name = text;
    o.command_line = "granular export-lammps " + text + " out";
    const LammpsExport e = export_lammps(s, o);
    EXPECT_EQ(lammps_commands(e.input), want_commands);
    // The data file: one title line, the rest as for a plain name.
    EXPECT_EQ(after_title(e.data), after_title(want.data));
    EXPECT_FALSE(control_character_at(e.data.substr(0, e.data.find('\n'))));
    EXPECT_EQ(e.masses, want.masses);
  }
  // Plain text is written as it is.
  EXPECT_NE(want.input.find("granular scene 'scene' ("), std::string::npos);
  Settings s = plain;
  s.name = "evil\nshell touch PWNED";
  EXPECT_NE(export_lammps(s, o).input.find("granular scene 'evil\\x0ashell touch PWNED' ("), std::string::npos);
}

TEST(LammpsExport, LammpsRunsAHostileNameAsAComment) {
  REQUIRE_LAMMPS();
  const fs::path dir = work_dir("hostile_name");
  Settings s = load_preset("seed");
  LammpsExportOptions o;
  o.run_steps = 1;
  for (std::size_t k = 0; k < hostile_texts().size(); ++k) {
    s.name = hostile_texts()[k];
    o.command_line = "granular export-lammps " + hostile_texts()[k];
    write_lammps_export(dir.string(), export_lammps(s, o));
    const int rc = run_lammps(dir);
    EXPECT_FALSE(fs::exists(dir / "PWNED")) << escape_control_characters(hostile_texts()[k]);
    ASSERT_EQ(rc, 0) << escape_control_characters(hostile_texts()[k]) << "\n" << slurp(dir / "screen.txt");
    // The run itself happened: the one step was taken.
    EXPECT_NE(slurp(dir / "log.lammps").find("Loop time of"), std::string::npos);
  }
}

// ---- trajectories ----

// The seed's scene as it is (no clamp): gran/hooke k_n 0 gamma_n 0 0 0, walls,
// free-wall contacts with the wall particle's mass in m_ij.
TEST(LammpsAgreement, SeedWallsGranHooke) {
  REQUIRE_LAMMPS();
  const DenseState d = dense_state(seed_scene(false), 0.86, 200);
  const Agreement a = compare(d, "seed_gran_hooke");
  EXPECT_EQ(a.pair_style, "gran/hooke");
  EXPECT_EQ(a.initial_position, 0.0);  // %.17g reads back exactly
  EXPECT_LE(a.max_position, kTolerance);
}

// contact.non_attractive = true: gran/hooke with limit_damping.
TEST(LammpsAgreement, SeedWallsGranHookeClamped) {
  REQUIRE_LAMMPS();
  const DenseState d = dense_state(seed_scene(true), 0.86, 200);
  const Agreement a = compare(d, "seed_gran_hooke_clamped");
  EXPECT_LE(a.max_position, kTolerance);
}

// pair_style granular (hooke, damping mass_velocity), with and without the clamp.
TEST(LammpsAgreement, SeedWallsPairGranular) {
  REQUIRE_LAMMPS();
  for (bool clamp : {false, true}) {
    const DenseState d = dense_state(seed_scene(clamp), 0.86, 200);
    const Agreement a = compare(d, clamp ? "seed_granular_clamped" : "seed_granular", LammpsPairStyle::Granular);
    EXPECT_EQ(a.pair_style, "granular");
    EXPECT_LE(a.max_position, kTolerance) << (clamp ? "clamped" : "unclamped");
  }
}

// A fully periodic box (no walls, isotropic affine compression), 500 grains.
TEST(LammpsAgreement, PeriodicBoxGranHooke) {
  REQUIRE_LAMMPS();
  const DenseState d = dense_state(load_preset("periodic"), 0.85, 200);
  const Agreement a = compare(d, "periodic_gran_hooke");
  EXPECT_LE(a.max_position, kTolerance);
}

// The same state over two MPI ranks: LAMMPS's domain decomposition changes the
// summation order only.
TEST(LammpsAgreement, SeedWallsTwoMpiRanks) {
  REQUIRE_LAMMPS();
  if (mpirun().empty()) GTEST_SKIP() << "no mpirun found at configure time (apt-get install openmpi-bin)";
  const DenseState d = dense_state(seed_scene(false), 0.86, 200);
  const Agreement a = compare(d, "seed_gran_hooke_np2", LammpsPairStyle::GranHooke, 2);
  EXPECT_LE(a.max_position, kTolerance);
}

// The comparison sees a one-convention mismatch: the engine clamped, LAMMPS not
// (the export made from the unclamped law) part within the run.
TEST(LammpsAgreement, DetectsAClampMismatch) {
  REQUIRE_LAMMPS();
  DenseState d = dense_state(seed_scene(true), 0.86, 200);
  d.world.law.non_attractive = true;
  World w(d.state, d.box, d.world);
  for (long long k = 0; k < kSteps; ++k) w.step();
  WorldSettings unclamped = d.world;
  unclamped.law.non_attractive = false;
  LammpsExportOptions o;
  o.run_steps = kSteps;
  o.dump_every = kSteps;
  const fs::path dir = work_dir("clamp_mismatch");
  write_lammps_export(dir.string(), export_lammps(d.settings, d.state, d.box, unclamped, o));
  ASSERT_EQ(run_lammps(dir), 0) << slurp(dir / "screen.txt");
  const std::vector<LammpsDumpFrame> frames = read_lammps_dump((dir / "dump.granular").string());
  ASSERT_EQ(frames.size(), 2u);
  double max_dx = 0;
  for (std::size_t r = 0; r < frames[1].id.size(); ++r) {
    const int i = static_cast<int>(frames[1].id[r]) - 1;
    max_dx = std::max({max_dx, std::abs(minimum_image(frames[1].x[r] - w.state().x[i], d.box.width)),
                       std::abs(frames[1].y[r] - w.state().y[i])});
  }
  std::printf("[ lammps   ] engine clamped, LAMMPS not: max |dx| = %.3g after %lld steps\n", max_dx, kSteps);
  EXPECT_GT(max_dx, 1e3 * kTolerance);
}

// ---- the exported protocol runs in LAMMPS and meets the engine's grid exactly ----

TEST(LammpsProtocol, SeedSweepRecordsTheSameGrid) {
  REQUIRE_LAMMPS();
  Settings s = load_preset("seed");
  s.protocol.nu_end = 0.78;
  Experiment engine(s);
  while (!engine.done()) engine.advance(1 << 20);

  const fs::path dir = work_dir("protocol_seed");
  write_lammps_export(dir.string(), export_lammps(s));
  ASSERT_EQ(run_lammps(dir), 0) << slurp(dir / "screen.txt");
  std::ifstream f(dir / "relaxed.granular.csv");
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line, "index,grid_index,step,time,nu,height,E_k,ke_mean,Z,P_top,P_bottom");
  std::size_t row = 0;
  while (std::getline(f, line)) {
    ASSERT_LT(row, engine.rows().size());
    const Measurement& m = engine.rows()[row];
    long long index = 0, k = 0, step = 0;
    double time = 0, nu = 0, height = 0, ek = 0, ke_mean = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lld,%lld,%lf,%lf,%lf,%lf,%lf", &index, &k, &step, &time, &nu, &height,
                          &ek, &ke_mean),
              8)
        << line;
    EXPECT_EQ(index, static_cast<long long>(row));
    EXPECT_EQ(k, m.grid_index);
    EXPECT_EQ(nu, m.nu) << "the grid is met exactly in both";
    EXPECT_EQ(height, m.height);
    EXPECT_LE(ke_mean, s.protocol.relaxation_threshold);
    std::printf("[ lammps   ] relaxed state %zu: nu = %.4f, LAMMPS step %lld, engine step %lld\n", row, nu, step,
                m.step);
    ++row;
  }
  EXPECT_EQ(row, engine.rows().size());
}

TEST(LammpsProtocol, PeriodicSweepRecordsTheSameGrid) {
  REQUIRE_LAMMPS();
  Settings s = load_preset("periodic");
  s.grains.count = 200;
  s.box.width = 15;
  s.protocol.nu_start = 0.80;
  s.protocol.nu_end = 0.81;
  Experiment engine(s);
  while (!engine.done()) engine.advance(1 << 20);

  const fs::path dir = work_dir("protocol_periodic");
  write_lammps_export(dir.string(), export_lammps(s));
  ASSERT_EQ(run_lammps(dir), 0) << slurp(dir / "screen.txt");
  std::ifstream f(dir / "relaxed.granular.csv");
  std::string line;
  ASSERT_TRUE(std::getline(f, line));
  EXPECT_EQ(line, "index,grid_index,step,time,nu,height,E_k,ke_mean,Z,P_virial");
  std::size_t row = 0;
  while (std::getline(f, line)) {
    ASSERT_LT(row, engine.rows().size());
    long long index = 0, k = 0, step = 0;
    double time = 0, nu = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lld,%lld,%lld,%lf,%lf", &index, &k, &step, &time, &nu), 5) << line;
    EXPECT_EQ(k, engine.rows()[row].grid_index);
    // change_box remaps through LAMMPS's lamda coordinates: the box sides agree to
    // round-off, not bit for bit.
    EXPECT_NEAR(nu, engine.rows()[row].nu, 1e-12);
    ++row;
  }
  EXPECT_EQ(row, engine.rows().size());
}

}  // namespace
