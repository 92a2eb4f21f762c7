// The one atomic file write (atomic_file.hpp): whole or absent, only over a
// regular file, the temporary gone on every failure. Issue 31, items 2 and 4.
//
// The full disk is a small tmpfs and the failed rename a bind mount over the
// target; both need root (mount), and are skipped with a message without it.
// Devices are made with mknod in a scratch folder (root), FIFOs with mkfifo.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granular/atomic_file.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"

namespace {

namespace fs = std::filesystem;
using namespace granular;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("granular_atomic_" + name + "_" + std::to_string(::getpid()));
  std::error_code ec;
  fs::remove_all(d, ec);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Every entry of the folder but `keep`: a temporary left behind shows here.
std::vector<std::string> others(const fs::path& dir, const std::string& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != keep) out.push_back(e.path().filename().string());
  return out;
}

std::string error_text(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Output);
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

bool root() { return ::geteuid() == 0; }

// A mount for the length of a test, or the reason there is none.
struct Mount {
  fs::path at;
  std::string why_not;
  Mount(const std::string& args, fs::path where) : at(std::move(where)) {
    if (!root()) {
      why_not = "needs root (mount)";
      return;
    }
    const std::string cmd = "mount " + args + " '" + at.string() + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) why_not = "mount " + args + " failed (no CAP_SYS_ADMIN here?)";
  }
  ~Mount() {
    if (why_not.empty()) (void)std::system(("umount '" + at.string() + "'").c_str());
  }
};

TEST(AtomicFile, WritesWholeAndReplacesWithoutATemporary) {
  const fs::path d = scratch("whole");
  const fs::path p = d / "a.txt";
  write_file_atomically(p.string(), "first\n", "fix");
  EXPECT_EQ(slurp(p), "first\n");
  write_file_atomically(p.string(), std::string(3 << 20, 'x'), "fix");  // more than one buffer
  EXPECT_EQ(slurp(p), std::string(3 << 20, 'x'));
  EXPECT_TRUE(others(d, "a.txt").empty());
  // Streamed in pieces; nothing under the name before commit, nothing left when
  // not committed.
  {
    AtomicFile f((d / "b.txt").string(), "fix");
    f.write("one ");
    f.write("two");
    EXPECT_FALSE(fs::exists(d / "b.txt"));
  }
  EXPECT_FALSE(fs::exists(d / "b.txt"));
  AtomicFile f((d / "b.txt").string(), "fix");
  f.write("one ");
  f.write("two");
  f.commit();
  EXPECT_EQ(slurp(d / "b.txt"), "one two");
  fs::remove_all(d);
}

TEST(AtomicFile, AFifoIsRefusedNamedAndLeftAsItIs) {
  const fs::path d = scratch("fifo");
  const fs::path p = d / "pipe";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  const std::string why = atomic_write_problem(p.string());
  EXPECT_NE(why.find("'" + p.string() + "' is a FIFO (named pipe), not a regular file"), std::string::npos) << why;
  const std::string what = error_text([&] { write_file_atomically(p.string(), "x", "choose another path"); });
  EXPECT_NE(what.find("cannot write '" + p.string() + "': '" + p.string() + "' is a FIFO"), std::string::npos) << what;
  EXPECT_NE(what.find("choose another path."), std::string::npos) << what;
  struct stat st {};
  ASSERT_EQ(::lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_TRUE(others(d, "pipe").empty());
  fs::remove_all(d);
}

TEST(AtomicFile, ACharacterDeviceIsRefusedAndStaysADevice) {
  if (!root()) GTEST_SKIP() << "mknod of a character device needs root";
  const fs::path d = scratch("device");
  const fs::path p = d / "null";
  ASSERT_EQ(::mknod(p.c_str(), S_IFCHR | 0666, makedev(1, 3)), 0);  // as /dev/null
  const std::string what = error_text([&] { write_configuration(p.string(), State{}); });
  EXPECT_NE(what.find("cannot write configuration file '" + p.string() + "'"), std::string::npos) << what;
  EXPECT_NE(what.find("is a character device, not a regular file"), std::string::npos) << what;
  struct stat st {};
  ASSERT_EQ(::lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // Through a link too: the device it names is refused, the link stays.
  fs::create_symlink(p, d / "link");
  EXPECT_NE(atomic_write_problem((d / "link").string()).find("(which leads to '" + p.string() + "') is a character device"),
            std::string::npos)
      << atomic_write_problem((d / "link").string());
  EXPECT_THROW(write_file_atomically((d / "link").string(), "x", ""), Error);
  EXPECT_TRUE(fs::is_symlink(d / "link"));
  EXPECT_EQ(others(d, "").size(), 2u);
  fs::remove_all(d);
}

TEST(AtomicFile, ALinkIsFollowedAndKept) {
  const fs::path d = scratch("link");
  write_file_atomically((d / "real.txt").string(), "old", "");
  fs::create_symlink("real.txt", d / "link.txt");
  write_file_atomically((d / "link.txt").string(), "new", "");
  EXPECT_TRUE(fs::is_symlink(d / "link.txt"));
  EXPECT_EQ(slurp(d / "real.txt"), "new");
  EXPECT_EQ(others(d, "").size(), 2u);
  fs::remove_all(d);
}

TEST(AtomicFile, MissingFolderAndFolderTargetAreNamed) {
  const fs::path d = scratch("folders");
  EXPECT_EQ(atomic_write_problem((d / "no" / "x").string()), "the folder '" + (d / "no").string() + "' does not exist");
  EXPECT_EQ(atomic_write_problem(d.string()), "'" + d.string() + "' is a folder");
  EXPECT_EQ(atomic_write_problem((d / "x").string()), "");
  const std::string what = error_text([&] { write_file_atomically((d / "no" / "x").string(), "x", "fix it"); });
  EXPECT_NE(what.find("No such file or directory; fix it."), std::string::npos) << what;
  fs::remove_all(d);
}

// The target turned into something else between the start and the rename: the
// rename is refused and the temporary removed.
TEST(AtomicFile, ARefusedRenameRemovesTheTemporary) {
  const fs::path d = scratch("refused");
  const fs::path p = d / "out";
  AtomicFile f(p.string(), "fix");
  f.write("data");
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  const std::string what = error_text([&] { f.commit(); });
  EXPECT_NE(what.find("is a FIFO"), std::string::npos) << what;
  EXPECT_TRUE(others(d, "out").empty());
  fs::remove_all(d);
}

TEST(AtomicFile, AFailedRenameKeepsTheEarlierFileAndRemovesTheTemporary) {
  const fs::path d = scratch("rename");
  const fs::path p = d / "target.csv", over = d / "over.csv";
  write_file_atomically(p.string(), "earlier\n", "");
  write_file_atomically(over.string(), "mounted\n", "");
  {
    Mount m("--bind '" + over.string() + "'", p);  // rename over a mount point: EBUSY
    if (!m.why_not.empty()) GTEST_SKIP() << "a failed rename is made by a bind mount, which " << m.why_not;
    const std::string what = error_text([&] { write_file_atomically(p.string(), "new\n", "fix"); });
    EXPECT_NE(what.find("cannot rename '"), std::string::npos) << what;
    EXPECT_NE(what.find("over it: Device or resource busy"), std::string::npos) << what;
    EXPECT_EQ(slurp(p), "mounted\n");
    EXPECT_EQ(others(d, "target.csv"), std::vector<std::string>{"over.csv"});
  }
  EXPECT_EQ(slurp(p), "earlier\n");
  fs::remove_all(d);
}

TEST(AtomicFile, AFullDiskKeepsTheEarlierFileAndRemovesTheTemporary) {
  const fs::path d = scratch("full");
  Mount m("-t tmpfs -o size=64k tmpfs", d);
  if (!m.why_not.empty()) GTEST_SKIP() << "the full disk is a 64 KiB tmpfs, which " << m.why_not;
  const fs::path p = d / "state.csv";
  write_file_atomically(p.string(), "an earlier file\n", "");
  const std::string what =
      error_text([&] { write_file_atomically(p.string(), std::string(200 << 10, 'x'), "free some disk space"); });
  EXPECT_NE(what.find("No space left on device; free some disk space."), std::string::npos) << what;
  EXPECT_EQ(slurp(p), "an earlier file\n");
  EXPECT_TRUE(others(d, "state.csv").empty());
  // In pieces, as a configuration is written.
  State s;
  s.resize(5000);
  const std::string streamed = error_text([&] { write_configuration(p.string(), s); });
  EXPECT_NE(streamed.find("an earlier file there is left as it was"), std::string::npos) << streamed;
  EXPECT_EQ(slurp(p), "an earlier file\n");
  EXPECT_TRUE(others(d, "state.csv").empty());
}

}  // namespace
