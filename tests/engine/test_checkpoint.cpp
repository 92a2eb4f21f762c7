// Checkpoints (checkpoint.hpp): the file round-trips bit-exactly, a resumed run
// gives the rows of an uninterrupted one bit for bit, and a damaged file is an
// ErrorKind::Input that names it.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <unistd.h>
#include <string>
#include <vector>

#include "granular/checkpoint.hpp"
#include "granular/error.hpp"
#include "granular/presets.hpp"
#include "granular/scene_file.hpp"

using namespace granular;
namespace fs = std::filesystem;

namespace {

// The seed preset, cut short: 4 recorded states after the approach (~56k steps).
Settings short_seed() { return load_preset("seed", {"protocol.nu_end=0.78"}); }

OutputSettings outputs() {
  OutputSettings o;
  o.csv = "results.csv";
  o.dump = "final.csv";
  return o;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_array_bits(const Eigen::ArrayXd& a, const Eigen::ArrayXd& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0) << what << " differs";
}

void expect_state_bits(const State& a, const State& b) {
  EXPECT_EQ(a.n_free, b.n_free);
  expect_array_bits(a.x, b.x, "x");
  expect_array_bits(a.y, b.y, "y");
  expect_array_bits(a.vx, b.vx, "vx");
  expect_array_bits(a.vy, b.vy, "vy");
  expect_array_bits(a.fx, b.fx, "fx");
  expect_array_bits(a.fy, b.fy, "fy");
  expect_array_bits(a.radius, b.radius, "radius");
  expect_array_bits(a.mass, b.mass, "mass");
  expect_array_bits(a.inv_mass, b.inv_mass, "inv_mass");
  EXPECT_EQ(a.kind, b.kind);
}

// Every Measurement field, bit for bit (NaN == NaN when the bits agree).
void expect_row_bits(const Measurement& a, const Measurement& b, std::size_t row) {
  SCOPED_TRACE("row " + std::to_string(row));
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.grid_index, b.grid_index);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.rattlers, b.rattlers);
  EXPECT_EQ(a.contacts, b.contacts);
  EXPECT_EQ(a.wall_contacts, b.wall_contacts);
  EXPECT_EQ(a.relax_steps, b.relax_steps);
  const std::pair<const char*, std::pair<double, double>> doubles[] = {
      {"time", {a.time, b.time}},
      {"nu", {a.nu, b.nu}},
      {"nu_bulk", {a.nu_bulk, b.nu_bulk}},
      {"height", {a.height, b.height}},
      {"z", {a.z, b.z}},
      {"z_rattler_free", {a.z_rattler_free, b.z_rattler_free}},
      {"potential", {a.potential, b.potential}},
      {"kinetic", {a.kinetic, b.kinetic}},
      {"pressure_top", {a.pressure_top, b.pressure_top}},
      {"pressure_bottom", {a.pressure_bottom, b.pressure_bottom}},
      {"pressure_virial", {a.pressure_virial, b.pressure_virial}},
      {"stress_yy", {a.stress_yy, b.stress_yy}},
      {"external_work", {a.external_work, b.external_work}},
      {"dissipated", {a.dissipated, b.dissipated}},
      {"ledger_residual", {a.ledger_residual, b.ledger_residual}},
  };
  for (const auto& [name, v] : doubles) EXPECT_TRUE(same_bits(v.first, v.second)) << name << ": " << v.first << " vs " << v.second;
}

void expect_rows_bits(const std::vector<Measurement>& a, const std::vector<Measurement>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) expect_row_bits(a[i], b[i], i);
}

void expect_checkpoint_bits(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.scene_toml, b.scene_toml);
  EXPECT_EQ(scene_to_toml(a.settings), scene_to_toml(b.settings));
  EXPECT_EQ(a.output.csv, b.output.csv);
  EXPECT_EQ(a.output.dump, b.output.dump);
  EXPECT_TRUE(same_bits(a.world.dt, b.world.dt));
  EXPECT_TRUE(same_bits(a.world.law.k_n, b.world.law.k_n));
  EXPECT_TRUE(same_bits(a.world.law.gamma_n, b.world.law.gamma_n));
  EXPECT_EQ(a.world.law.non_attractive, b.world.law.non_attractive);
  EXPECT_EQ(a.world.damping, b.world.damping);
  EXPECT_TRUE(same_bits(a.world.skin, b.world.skin));
  expect_state_bits(a.state, b.state);
  EXPECT_EQ(a.box.periodic_y, b.box.periodic_y);
  for (auto [x, y] : {std::pair{a.box.width, b.box.width}, {a.box.height, b.box.height},
                      {a.box.y_bottom, b.box.y_bottom}, {a.box.y_top, b.box.y_top},
                      {a.box.wall_radius, b.box.wall_radius}})
    EXPECT_TRUE(same_bits(x, y));
  EXPECT_TRUE(same_bits(a.counters.time, b.counters.time));
  EXPECT_EQ(a.counters.steps, b.counters.steps);
  for (auto [x, y] : {std::pair{a.counters.ledger.initial, b.counters.ledger.initial},
                      {a.counters.ledger.external_work, b.counters.ledger.external_work},
                      {a.counters.ledger.dissipated, b.counters.ledger.dissipated},
                      {a.counters.ledger.kinetic, b.counters.ledger.kinetic},
                      {a.counters.ledger.potential, b.counters.ledger.potential},
                      {a.counters.last_dissipation, b.counters.last_dissipation}})
    EXPECT_TRUE(same_bits(x, y));
  EXPECT_EQ(a.protocol.grid_index, b.protocol.grid_index);
  EXPECT_EQ(a.protocol.relax_steps, b.protocol.relax_steps);
  EXPECT_EQ(a.protocol.rows_recorded, b.protocol.rows_recorded);
  EXPECT_EQ(a.protocol.done, b.protocol.done);
  expect_rows_bits(a.rows, b.rows);
}

// Runs to exactly `steps` MD steps (any step: inside a relaxation too) and returns
// the checkpoint there.
Checkpoint checkpoint_after(Experiment& e, long long steps) {
  while (!e.done() && e.world().steps() < steps) e.advance(steps - e.world().steps());
  return make_checkpoint(e, outputs());
}

void run_to_end(Experiment& e) {
  while (!e.done()) e.advance(4096);
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("granular_test_checkpoint_" + std::to_string(::getpid()) + "_" + name);
}

void expect_input_error(const std::string& bytes, const std::string& name, const std::string& context) {
  try {
    parse_checkpoint(bytes, name);
    ADD_FAILURE() << context << ": no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << context << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << context << ": " << e.what();
  }
}

// One checkpoint after some rows, shared by the format tests (a run of ~50k steps).
const Checkpoint& sample() {
  static const Checkpoint c = [] {
    Experiment e(short_seed());
    return checkpoint_after(e, 40000);
  }();
  return c;
}

TEST(Checkpoint, SampleIsTakenInsideARelaxationWithRows) {
  EXPECT_GT(sample().protocol.relax_steps, 0);
  EXPECT_GE(sample().rows.size(), 2u);
  EXPECT_EQ(sample().counters.steps, 40000);
}

TEST(Checkpoint, BytesRoundTripBitExact) {
  const std::string bytes = serialize_checkpoint(sample());
  EXPECT_EQ(bytes.substr(0, 8), "GRANCKPT");
  const Checkpoint back = parse_checkpoint(bytes, "memory");
  expect_checkpoint_bits(sample(), back);
  EXPECT_EQ(serialize_checkpoint(back), bytes);
}

TEST(Checkpoint, FileRoundTripLeavesNoTemporary) {
  const fs::path p = temp_path("roundtrip.ckpt");
  write_checkpoint(p.string(), sample());
  EXPECT_TRUE(fs::exists(p));
  auto temporaries = [&p] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(p.parent_path()))
      n += e.path().filename().string().rfind("roundtrip.ckpt.", 0) == 0;
    return n;
  };
  EXPECT_EQ(temporaries(), 0);
  expect_checkpoint_bits(sample(), read_checkpoint(p.string()));
  // Writing again replaces it whole.
  write_checkpoint(p.string(), sample());
  expect_checkpoint_bits(sample(), read_checkpoint(p.string()));
  EXPECT_EQ(temporaries(), 0);
  fs::remove(p);
}

TEST(Checkpoint, NonFiniteValuesKeepTheirBits) {
  Checkpoint c = sample();
  c.rows.front().nu_bulk = std::numeric_limits<double>::quiet_NaN();
  c.rows.back().pressure_top = -0.0;
  c.state.vx[0] = std::numeric_limits<double>::denorm_min();
  const Checkpoint back = parse_checkpoint(serialize_checkpoint(c), "memory");
  expect_checkpoint_bits(c, back);
}

// A file forged to pass the checksum (x = NaN, the checksum recomputed) is refused,
// naming the particle and the value, instead of resuming into another nu_c.
TEST(Checkpoint, StatesNoRunReachesAreRefused) {
  const auto forged = [](auto change) {
    Checkpoint c = sample();
    change(c);
    return serialize_checkpoint(c);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [bytes, what] : {std::pair{forged([&](Checkpoint& c) { c.state.x[3] = nan; }), "particle 3 has x = nan"},
                                    std::pair{forged([](Checkpoint& c) { c.state.vy[5] = INFINITY; }), "particle 5 has vy = inf"},
                                    std::pair{forged([](Checkpoint& c) { c.state.radius[0] = -0.5; }), "particle 0 has radius = -0.5"},
                                    std::pair{forged([](Checkpoint& c) { c.state.mass[7] = 0.0; }), "particle 7 has mass = 0"},
                                    std::pair{forged([&](Checkpoint& c) { c.box.y_top = nan; }), "the box or the clock holds nan"}}) {
    try {
      parse_checkpoint(bytes, "forged.ckpt");
      ADD_FAILURE() << "accepted: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}

// The central property: stopping and resuming changes no bit of any row.
TEST(Checkpoint, ResumedRunEqualsUninterruptedRun) {
  Experiment reference(short_seed());
  run_to_end(reference);
  ASSERT_EQ(reference.rows().size(), 4u);

  // In the unrecorded approach (before any row), between rows, and in the middle
  // of a relaxation where the grains move and touch.
  for (long long stop_at : {2000LL, 40000LL, 40777LL}) {
    SCOPED_TRACE("stopped at step " + std::to_string(stop_at));
    Experiment first(short_seed());
    const Checkpoint saved = checkpoint_after(first, stop_at);
    const Checkpoint loaded = parse_checkpoint(serialize_checkpoint(saved), "memory");
    std::unique_ptr<Experiment> resumed = resume(loaded);
    expect_state_bits(saved.state, resumed->world().state());  // forces kept, not recomputed
    EXPECT_EQ(resumed->world().steps(), saved.counters.steps);
    EXPECT_EQ(resumed->rows().size(), saved.rows.size());
    run_to_end(*resumed);
    expect_rows_bits(reference.rows(), resumed->rows());
    expect_state_bits(reference.world().state(), resumed->world().state());
    EXPECT_EQ(reference.world().steps(), resumed->world().steps());
    EXPECT_TRUE(same_bits(reference.world().time(), resumed->world().time()));
    EXPECT_TRUE(same_bits(reference.world().ledger().dissipated, resumed->world().ledger().dissipated));
  }
}

// Resuming keeps the saved forces: inside a relaxation they were computed with
// the dashpot on the half-step velocity, which a fresh force pass on v(t) would
// not repeat (the reason an earlier version could resume only after compressions).
TEST(Checkpoint, ResumeKeepsTheSavedForcesInsideARelaxation) {
  Experiment e(short_seed());
  const Checkpoint inside = checkpoint_after(e, 20777);
  ASSERT_GT(inside.protocol.relax_steps, 0);
  const std::unique_ptr<Experiment> resumed = resume(inside);
  expect_state_bits(inside.state, resumed->world().state());
  e.advance(1000);
  resumed->advance(1000);
  expect_state_bits(e.world().state(), resumed->world().state());
}

TEST(Checkpoint, LiveGammaIsStoredInTheScene) {
  Experiment e(short_seed());
  e.set_parameter("contact.gamma_n", 1.25);
  EXPECT_EQ(e.settings().contact.gamma_n, 1.25);  // the one truth
  EXPECT_EQ(e.settings().time.dt, e.world().settings().dt);  // pinned: it derived from gamma_n
  const Checkpoint c = make_checkpoint(e, outputs());
  EXPECT_EQ(c.settings.contact.gamma_n, 1.25);
  const auto resumed = resume(c);
  EXPECT_EQ(resumed->world().settings().law.gamma_n, 1.25);
  EXPECT_EQ(resumed->world().settings().dt, e.world().settings().dt);  // pinned, not re-derived
}

// A file name is bytes: any name a run accepted must resume, UTF-8 or not (the
// stored scene is TOML, which is UTF-8 only; OUTP keeps the bytes).
TEST(Checkpoint, NamesThatAreNotUtf8RoundTrip) {
  Settings s = short_seed();
  s.name = "sc\xe8ne \xff\xfe \xc3\xa9t\xc3\xa9";  // Latin-1 bytes, then valid UTF-8 (\u00e9t\u00e9)
  Experiment e(s);
  e.advance(100);
  OutputSettings out;
  out.csv = "r\xe9sultats.csv";
  out.dump = "\xed\xa0\x80.csv";  // an encoded surrogate: not UTF-8 either
  out.trajectory = "tr\xe4j";
  out.trajectory_format = TrajectoryFormat::Vtk;
  out.trajectory_every = 77;
  const Checkpoint c = make_checkpoint(e, out);
  const Checkpoint back = parse_checkpoint(serialize_checkpoint(c), "memory");
  EXPECT_EQ(back.settings.name, s.name);
  EXPECT_EQ(back.output.csv, out.csv);
  EXPECT_EQ(back.output.dump, out.dump);
  EXPECT_EQ(back.output.trajectory, out.trajectory);
  EXPECT_EQ(back.output.trajectory_format, TrajectoryFormat::Vtk);
  EXPECT_EQ(back.output.trajectory_every, 77);
  EXPECT_EQ(back.settings.output.csv, out.csv);
  EXPECT_NE(back.scene_toml.find("name = \"sc?ne ?? \xc3\xa9t\xc3\xa9\""), std::string::npos) << back.scene_toml;
  EXPECT_EQ(serialize_checkpoint(back), serialize_checkpoint(c));
  const auto resumed = resume(back);
  EXPECT_EQ(resumed->world().steps(), e.world().steps());
}

TEST(Checkpoint, ChangedWorldSettingsAreRefusedOnResume) {
  Checkpoint c = sample();
  c.world.dt *= 1.5;  // as if the initial configuration's grains had changed
  try {
    resume(c);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
}

// The bytes with one section's body edited, its length, the payload length and
// the checksum made to match: a file as an older (or a forging) writer made it.
std::string with_section(const std::string& bytes, const std::string& tag, void (*edit)(std::string&)) {
  constexpr std::size_t kHeader = 24;
  auto le64 = [](const char* p) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
    return v;
  };
  auto put64 = [](std::string& out, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  std::string payload;
  for (std::size_t pos = kHeader; pos < bytes.size() - 8;) {
    const std::string t = bytes.substr(pos, 4);
    const auto n = static_cast<std::size_t>(le64(bytes.data() + pos + 4));
    std::string body = bytes.substr(pos + 12, n);
    if (t == tag) edit(body);
    payload += t;
    put64(payload, body.size());
    payload += body;
    pos += 12 + n;
  }
  std::string out = bytes.substr(0, 16);
  put64(out, payload.size());
  out += payload;
  put64(out, checkpoint_checksum(payload.data(), payload.size()));
  return out;
}

// The first k strings of a body (each a uint64 length and its bytes).
void keep_strings(std::string& body, int k) {
  std::size_t pos = 0;
  for (int i = 0; i < k; ++i) {
    std::uint64_t n = 0;
    for (int b = 0; b < 8; ++b) n |= static_cast<std::uint64_t>(static_cast<unsigned char>(body[pos + b])) << (8 * b);
    pos += 8 + static_cast<std::size_t>(n);
  }
  body.resize(pos);
}

// Files from before a group of fields was added (checkpoint.hpp: [names],
// [trajectory], [contact onset]) read with the group's defaults.
TEST(Checkpoint, OlderFilesWithoutTheAddedGroupsRead) {
  Checkpoint c = sample();
  c.output.trajectory = "frames";
  c.output.trajectory_format = TrajectoryFormat::Vtk;
  c.output.trajectory_every = 50;
  c.world.contact_onset = ContactOnset::Crossing;
  const std::string now = serialize_checkpoint(c);
  // Which groups a file read back with: their values, or the defaults.
  const auto expect_groups = [&c](const Checkpoint& back, bool names, bool trajectory, bool onset) {
    EXPECT_EQ(back.raw_strings, names);
    const OutputSettings defaults;
    const OutputSettings& want = trajectory ? c.output : defaults;
    EXPECT_EQ(back.output.trajectory, want.trajectory);
    EXPECT_EQ(back.output.trajectory_format, want.trajectory_format);
    EXPECT_EQ(back.output.trajectory_every, want.trajectory_every);
    EXPECT_EQ(back.world.contact_onset, onset ? ContactOnset::Crossing : ContactOnset::Step);
  };
  expect_groups(parse_checkpoint(now, "now.ckpt"), true, true, true);
  const auto cut_onset = [](std::string& b) { b.resize(b.size() - 8); };
  expect_groups(parse_checkpoint(with_section(now, "WRLD", cut_onset), "old.ckpt"), true, true, false);
  expect_groups(parse_checkpoint(with_section(now, "OUTP", [](std::string& b) { keep_strings(b, 4); }), "old.ckpt"),
                true, false, true);
  const Checkpoint first = parse_checkpoint(
      with_section(with_section(now, "OUTP", [](std::string& b) { keep_strings(b, 2); }), "WRLD", cut_onset),
      "first.ckpt");
  expect_groups(first, false, false, false);
  EXPECT_EQ(first.settings.name, c.settings.name);  // from the scene's TOML
  EXPECT_EQ(first.output.csv, c.output.csv);
  expect_state_bits(c.state, first.state);
  expect_rows_bits(c.rows, first.rows);
  // A file written before trajectories and contact onsets, kept in the fuzz corpus.
  std::ifstream f(std::string(GRANULAR_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/seed_one_row.ckpt",
                  std::ios::binary);
  ASSERT_TRUE(f) << "the corpus file";
  const std::string old((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const Checkpoint corpus = parse_checkpoint(old, "seed_one_row.ckpt");
  expect_groups(corpus, true, false, false);
  EXPECT_EQ(corpus.rows.size(), 1u);
  EXPECT_EQ(serialize_checkpoint(parse_checkpoint(serialize_checkpoint(corpus), "again")),
            serialize_checkpoint(corpus));
}

// An added group is absent or whole: a section that ends inside one is damaged.
TEST(Checkpoint, AnAddedGroupCutShortIsAnInputError) {
  const std::string now = serialize_checkpoint(sample());
  for (const auto& [bytes, what] :
       {std::pair{with_section(now, "OUTP", [](std::string& b) { keep_strings(b, 3); }), "[names] cut"},
        std::pair{with_section(now, "OUTP", [](std::string& b) { keep_strings(b, 5); }), "[trajectory] cut"},
        std::pair{with_section(now, "WRLD", [](std::string& b) { b.resize(b.size() - 4); }), "[contact onset] cut"}}) {
    try {
      parse_checkpoint(bytes, "cut.ckpt");
      ADD_FAILURE() << what << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << what;
      EXPECT_NE(std::string(e.what()).find("ends early"), std::string::npos) << what << ": " << e.what();
    }
  }
}

TEST(Checkpoint, TruncatedFileIsAnInputError) {
  const std::string bytes = serialize_checkpoint(sample());
  for (std::size_t len : {std::size_t{0}, std::size_t{5}, std::size_t{8}, std::size_t{23}, std::size_t{40},
                          bytes.size() / 2, bytes.size() - 9, bytes.size() - 1})
    expect_input_error(bytes.substr(0, len), "cut.ckpt", "truncated to " + std::to_string(len));
  // And through the file reader.
  const fs::path p = temp_path("truncated.ckpt");
  {
    std::ofstream out(p, std::ios::binary);
    out << bytes.substr(0, bytes.size() - 100);
  }
  try {
    read_checkpoint(p.string());
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

TEST(Checkpoint, EveryFlippedByteIsAnInputError) {
  const std::string bytes = serialize_checkpoint(sample());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    expect_input_error(bad, "flipped.ckpt", "byte " + std::to_string(i) + " flipped");
    if (HasFailure()) break;
  }
}

// A ROWS count whose size in bytes wraps round 2^64 to the section's length (found
// by fuzz_checkpoint, kept in its corpus): an input error, not a std::length_error.
TEST(Checkpoint, ARowCountThatWrapsIsAnInputError) {
  std::ifstream f(std::string(GRANULAR_SOURCE_DIR) + "/tests/fuzz/corpus/checkpoint/wrapping_row_count.ckpt",
                  std::ios::binary);
  ASSERT_TRUE(f) << "the corpus file";
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  constexpr std::size_t kHeader = 24;  // as the fuzzer does: a checksum forged to pass
  ASSERT_GT(bytes.size(), kHeader + 8);
  const std::uint64_t sum = checkpoint_checksum(bytes.data() + kHeader, bytes.size() - kHeader - 8);
  for (int k = 0; k < 8; ++k) bytes[bytes.size() - 8 + k] = static_cast<char>((sum >> (8 * k)) & 0xff);
  expect_input_error(bytes, "wrapped.ckpt", "a wrapping row count");
}

TEST(Checkpoint, ChecksumMismatchIsNamed) {
  std::string bad = serialize_checkpoint(sample());
  bad[bad.size() / 2] ^= 0x01;
  try {
    parse_checkpoint(bad, "x.ckpt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, OtherVersionIsAnInputError) {
  std::string bad = serialize_checkpoint(sample());
  bad[8] = static_cast<char>(kCheckpointVersion + 1);
  try {
    parse_checkpoint(bad, "v.ckpt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, MissingFileIsAnInputError) {
  try {
    read_checkpoint("/nonexistent/granular.ckpt");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/granular.ckpt"), std::string::npos) << e.what();
  }
}

TEST(Checkpoint, UnwritablePathIsAnOutputError) {
  try {
    write_checkpoint("/nonexistent/folder/granular.ckpt", sample());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/granular.ckpt"), std::string::npos) << e.what();
  }
}

}  // namespace

// A checkpoint keeps the box without its Lees-Edwards images: a sheared cell is
// refused rather than resumed unsheared.
TEST(Checkpoint, AShearedCellIsRefusedNotResumedUnsheared) {
  const Settings s = load_preset("periodic", {"grains.count=60", "box.width=8"});
  Experiment e(s);
  EXPECT_NO_THROW(make_checkpoint(e, s.output));
  e.world().shear_affine(1e-3);
  try {
    make_checkpoint(e, s.output);
    ADD_FAILURE() << "a sheared cell was checkpointed";
  } catch (const Error& err) {
    EXPECT_EQ(err.kind(), ErrorKind::Output);
    EXPECT_NE(std::string(err.what()).find("Lees-Edwards"), std::string::npos) << err.what();
  }
}
