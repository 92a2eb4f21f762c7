// The trajectory writer (trajectory.hpp): frames on disk whole, in order, a resumed
// trajectory without gap or duplicate, errors thrown where the run can see them.
// The file contents are checked by independent readers in tests/trajectory; here
// the writer's own contract, also under ThreadSanitizer (the tsan preset).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "granular/error.hpp"
#include "granular/trajectory.hpp"
#include "dense_packing.hpp"

namespace granular {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& name) {
  // The process id in the name: two builds' test runs (release, tsan) never share a folder.
  const fs::path p =
      fs::temp_directory_path() / ("granular_trajectory_writer_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p.string();
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A dense packing (contacts everywhere), moving a little.
World small_world() {
  DensePacking d = dense_packing(200);
  for (int i = 0; i < d.state.n_free; ++i) d.state.vx[i] = 1e-3 * ((i * 7) % 11 - 5), d.state.vy[i] = 1e-3 * ((i * 3) % 7 - 3);
  return World(d.state, d.box, d.world);
}

TEST(TrajectoryWriter, FramesFromTheRunningWorldAreWrittenWholeAndInOrder) {
  const std::string dir = fresh_dir("order");
  World w = small_world();
  {
    TrajectoryWriter writer(dir, TrajectoryFormat::Vtk);
    for (int k = 0; k < 12; ++k) {
      for (int s = 0; s < 25; ++s) w.step();
      writer.write_frame(capture_frame(w, false), k % 3 == 0);  // the engine steps on while it writes
    }
    writer.finish();
    EXPECT_EQ(writer.frames(), 12);
    EXPECT_EQ(writer.networks(), 4);
  }
  const std::vector<std::string> files = trajectory_files(dir);
  EXPECT_EQ(files.size(), 12u + 4u + 1u);  // frames, networks, the index
  const std::string pvd = read(fs::path(dir) / "trajectory.pvd");
  std::size_t at = 0;
  for (const std::string& f : files) {
    if (!f.ends_with(".vtp")) continue;
    const std::size_t found = pvd.find(f, at);
    ASSERT_NE(found, std::string::npos) << f << " missing or out of order in\n" << pvd;
    at = found;
    EXPECT_NE(read(fs::path(dir) / f).find("</VTKFile>"), std::string::npos) << f << " is not whole";
  }
  for (const auto& entry : fs::directory_iterator(dir)) EXPECT_NE(entry.path().extension(), ".tmp");
  // The frame captured is the world at that step, completed the same as a frame made at once.
  TrajectoryFrame a = capture_frame(w, true);
  complete_frame(a);
  const TrajectoryFrame b = make_trajectory_frame(w, true);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  EXPECT_GT(a.contacts.size(), 0u);
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].i, b.contacts[i].i);
    EXPECT_EQ(a.contacts[i].force, b.contacts[i].force);
  }
  // The contacts are World::contacts(), in its order.
  const std::vector<Contact> direct = w.contacts();
  ASSERT_EQ(direct.size(), a.contacts.size());
  for (std::size_t i = 0; i < direct.size(); ++i) {
    EXPECT_EQ(direct[i].i, a.contacts[i].i);
    EXPECT_EQ(direct[i].j, a.contacts[i].j);
    EXPECT_EQ(direct[i].force, a.contacts[i].force);
  }
}

TEST(TrajectoryWriter, AFreshTrajectoryRefusesAFolderThatHoldsOne) {
  const std::string dir = fresh_dir("refuse");
  World w = small_world();
  {
    TrajectoryWriter writer(dir, TrajectoryFormat::ExtXyz);
    writer.write_frame(capture_frame(w, false), true);
    writer.finish();
  }
  const std::string before = read(fs::path(dir) / trajectory_files(dir).front());
  try {
    TrajectoryWriter again(dir, TrajectoryFormat::ExtXyz);
    FAIL() << "a folder holding a trajectory was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    EXPECT_NE(std::string(e.what()).find("already holds 2 files"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nothing was overwritten"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read(fs::path(dir) / trajectory_files(dir).front()), before);
}

TEST(TrajectoryWriter, AResumedTrajectoryDropsFramesPastItsStepAndRebuildsTheIndex) {
  const std::string dir = fresh_dir("resume");
  World w = small_world();
  long long middle = 0;
  {
    TrajectoryWriter writer(dir, TrajectoryFormat::Vtk);
    for (int k = 0; k < 6; ++k) {
      for (int s = 0; s < 10; ++s) w.step();
      if (k == 2) middle = w.steps();
      writer.write_frame(capture_frame(w, false), false);
    }
    writer.finish();
  }
  ASSERT_EQ(trajectory_files(dir).size(), 7u);
  {
    TrajectoryWriter resumed(dir, TrajectoryFormat::Vtk, middle);  // as from a checkpoint at `middle`
    EXPECT_EQ(trajectory_files(dir).size(), 3u + 1u);  // frames up to it, and the old index
    resumed.finish();
  }
  World again = small_world();
  {
    TrajectoryWriter resumed(dir, TrajectoryFormat::Vtk, middle);
    for (int k = 0; k < 6; ++k) {
      for (int s = 0; s < 10; ++s) again.step();
      if (again.steps() > middle) resumed.write_frame(capture_frame(again, false), false);
    }
    resumed.finish();
  }
  const std::string pvd = read(fs::path(dir) / "trajectory.pvd");
  std::size_t entries = 0;
  for (std::size_t at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) ++entries;
  EXPECT_EQ(entries, 6u) << pvd;  // three kept (times read back from their files), three new: no duplicate
  EXPECT_EQ(trajectory_files(dir).size(), 7u);
}

TEST(TrajectoryWriter, AnUnwritableFolderIsAnOutputErrorNamingIt) {
  const std::string dir = fresh_dir("blocked");
  fs::create_directories(fs::path(dir).parent_path());
  { std::ofstream(dir) << "a file"; }
  try {
    TrajectoryWriter writer(dir + "/sub", TrajectoryFormat::ExtXyz);
    FAIL() << "a folder under a file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    EXPECT_NE(std::string(e.what()).find(dir), std::string::npos) << e.what();
  }
  fs::remove(dir);
}

}  // namespace
}  // namespace granular
