// Inputs that are not regular files (input_file.hpp, issue 31, items 7 and 10):
// /dev/zero never ended (memory grew to bad_alloc), a FIFO blocked the open for
// ever, and /proc/self/mem (every read fails, EIO) was read as an empty scene.
// Each reader refuses them at once, naming the path and what it is.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "granular/checkpoint.hpp"
#include "granular/configuration.hpp"
#include "granular/error.hpp"
#include "granular/scene_file.hpp"
#include "input_file.hpp"

namespace {

namespace fs = std::filesystem;
using namespace granular;

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

struct Reader {
  const char* what;
  std::function<void(const std::string&)> read;
};

const std::vector<Reader>& readers() {
  static const std::vector<Reader> r = {
      {"scene file", [](const std::string& p) { load_scene(p); }},
      {"configuration file", [](const std::string& p) { read_configuration(p); }},
      {"checkpoint", [](const std::string& p) { read_checkpoint(p); }},
  };
  return r;
}

TEST(InputFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  const fs::path d = fs::temp_directory_path() / ("granular_input_fifo_" + std::to_string(::getpid()));
  fs::create_directories(d);
  const fs::path fifo = d / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const Reader& r : readers()) {
    const std::string what = input_error([&] { r.read(fifo.string()); });
    EXPECT_NE(what.find(std::string("cannot read ") + r.what + " '" + fifo.string() + "': it is a FIFO (named pipe), "
                        "not a regular file"),
              std::string::npos)
        << what;
  }
  fs::remove_all(d);
}

TEST(InputFile, ADeviceIsRefusedAndAReadErrorIsAnError) {
  for (const Reader& r : readers()) {
    std::string what = input_error([&] { r.read("/dev/zero"); });
    EXPECT_NE(what.find("'/dev/zero': it is a character device, not a regular file"), std::string::npos) << what;
    what = input_error([&] { r.read("/proc/self/mem"); });  // a regular file whose every read fails
    EXPECT_NE(what.find(std::string("cannot read ") + r.what + " '/proc/self/mem': read error"), std::string::npos)
        << what;
  }
}

TEST(InputFile, AFileLargerThanTheCapIsRefusedWithTheCap) {
  const fs::path p = fs::temp_directory_path() / ("granular_input_cap_" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(p.c_str(), "w");
  ASSERT_TRUE(f);
  std::fclose(f);
  fs::resize_file(p, 1000);
  EXPECT_EQ(read_input_file(p.string(), "file", "", 1000).size(), 1000u);
  const std::string what = input_error([&] { read_input_file(p.string(), "test file", "", 999); });
  EXPECT_NE(what.find("it is larger than 999 bytes"), std::string::npos) << what;
  fs::remove(p);
}

}  // namespace
