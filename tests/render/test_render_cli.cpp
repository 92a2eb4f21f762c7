// `granular render` as a user runs it: the real binary, its files, messages and
// exit codes (2 bad option, 4 output not writable or no MP4 made, 7 no OSMesa /
// OpenGL 3.3 / ffmpeg).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "render/png_io.hpp"
#include "render/process.hpp"
#include "render_test_util.hpp"

namespace granular::render::testing {
namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
  double seconds = 0;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `env granular render ARGS` through the shell.
Result render(const std::string& name, const std::string& args, const std::string& env = "") {
  const fs::path dir = output_dir() / "cli" / name;
  fs::create_directories(dir);
  const std::string cmd = env + (env.empty() ? "" : " ") + "'" GRANULAR_BINARY "' render " + args + " > '" +
                          (dir / "stdout").string() + "' 2> '" + (dir / "stderr").string() + "'";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  Result r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout");
  r.err = slurp(dir / "stderr");
  return r;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = output_dir() / "cli" / (name + "_out");
  fs::remove_all(d);
  return d;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(RenderCli, WritesPngsOfTheChosenSizeForTheSeedPreset) {
  const fs::path d = fresh_dir("seed");
  const Result r = render("seed", "seed --out '" + d.string() + "' --size 320x200 --set protocol.nu_end=0.77");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  int pictures = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    ASSERT_EQ(e.path().extension(), ".png") << e.path();
    const Image img = read_png(e.path().string());
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(img.height, 200);
    ++pictures;
  }
  EXPECT_EQ(pictures, 3) << "relaxed states at nu = 0.75, 0.76, 0.77\n" << r.out;
  EXPECT_TRUE(fs::exists(d / "relaxed_0001_nu_0.760.png")) << r.out;
}

TEST(RenderCli, AtNuNamesFilesByNuAndRepeatsBitForBit) {
  const fs::path a = fresh_dir("at_nu_a"), b = fresh_dir("at_nu_b");
  const std::string opts = " --size 300x240 --at-nu 0.76,0.78 --set protocol.nu_end=0.78 --color-by rattlers";
  const Result ra = render("at_nu_a", "seed --out '" + a.string() + "'" + opts);
  const Result rb = render("at_nu_b", "seed --out '" + b.string() + "'" + opts);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  for (const char* f : {"nu_0.760.png", "nu_0.780.png"}) {
    ASSERT_TRUE(fs::exists(a / f)) << f << "\n" << ra.out;
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f << " differs between two runs";
  }
  EXPECT_FALSE(fs::exists(a / "nu_0.770.png"));
}

TEST(RenderCli, EveryKStepsAndAPresetByPath) {
  const fs::path d = fresh_dir("every");
  const Result r = render("every", std::string("'") + GRANULAR_SOURCE_DIR +
                                       "/assets/scenes/seed.toml' --out '" + d.string() +
                                       "' --size 200x150 --every 20000 --set protocol.nu_end=0.76");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "step_000020000.png")) << r.out;
}

TEST(RenderCli, NoOsMesaIsAClearMessage) {
  const Result r = render("no_osmesa", "seed --out '" + fresh_dir("no_osmesa").string() + "' --size 64x64",
                          "GRANULAR_OSMESA_LIBRARY=libdoesnotexist.so");
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_TRUE(has(r.err, "cannot load libdoesnotexist.so")) << r.err;
  EXPECT_TRUE(has(r.err, "apt-get install libosmesa6")) << r.err;
}

TEST(RenderCli, GlOlderThan33IsAClearMessage) {
  // Mesa's override makes the context too old to be made as 3.3 core.
  const Result r = render("gl32", "seed --out '" + fresh_dir("gl32").string() + "' --size 64x64",
                          "MESA_GL_VERSION_OVERRIDE=3.2");
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_TRUE(has(r.err, "OpenGL 3.3")) << r.err;
}

TEST(RenderCli, AnOutputPathThatCannotBeWrittenIsRefused) {
  const fs::path file = output_dir() / "cli" / "a_file";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "not a folder";
  const Result r = render("unwritable", "seed --out '" + (file / "pictures").string() + "' --size 64x64");
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_TRUE(has(r.err, "cannot make that folder")) << r.err;
  EXPECT_LT(r.seconds, 20) << "refused before the run";
}

TEST(RenderCli, SizesOfZeroOrBeyondTheGlLimitsAreRefused) {
  const std::string out = " --out '" + fresh_dir("size").string() + "'";
  Result r = render("size0", "seed" + out + " --size 0x100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "at least 1 pixel")) << r.err;
  r = render("size_huge", "seed" + out + " --size 100000x100");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "GL_MAX_RENDERBUFFER_SIZE")) << r.err;
  r = render("size_bad", "seed" + out + " --size big");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "WIDTHxHEIGHT")) << r.err;
}

TEST(RenderCli, AMomentThatNeverComesIsRefusedBeforeRunning) {
  const fs::path d = fresh_dir("never");
  Result r = render("never", "seed --out '" + d.string() + "' --at-nu 0.80,0.95");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "0.95 is a moment that never comes")) << r.err;
  EXPECT_TRUE(has(r.err, "nu_end")) << r.err;
  EXPECT_LT(r.seconds, 20);
  EXPECT_FALSE(fs::exists(d)) << "nothing was run or written";
  r = render("never_low", "seed --out '" + d.string() + "' --at-nu 0.5");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "nu_start")) << r.err;
}

TEST(RenderCli, BadOptionsAreNamed) {
  const std::string out = " --out '" + fresh_dir("bad").string() + "'";
  Result r = render("bad_preset", "nosuchpreset" + out);
  EXPECT_EQ(r.exit_code, 3);  // as `granular run nosuchpreset`: one resolver, one code
  EXPECT_TRUE(has(r.err, "teaching")) << "names the presets: " << r.err;
  r = render("bad_colormap", "seed" + out + " --colormap jet");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(has(r.err, "viridis")) << r.err;
  r = render("bad_scale", "seed" + out + " --force-scale -3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "--force-scale")) << r.err;
  r = render("bad_set", "seed" + out + " --set protocol.nu_ned=0.8");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r.err, "nu_end")) << "suggests the key: " << r.err;
}

TEST(RenderCli, Mp4WithoutFfmpegSaysToInstallItAndKeepsThePngs) {
  const fs::path d = fresh_dir("mp4");
  const Result r = render("mp4", "seed --out '" + d.string() + "' --size 64x48 --set protocol.nu_end=0.76 --mp4",
                          "PATH=/nonexistent");
  EXPECT_EQ(r.exit_code, 7);
  EXPECT_TRUE(has(r.err, "apt-get install ffmpeg")) << r.err;
  EXPECT_TRUE(has(r.err, "PNG pictures are still in")) << r.err;
  EXPECT_TRUE(fs::exists(d / "relaxed_0000_nu_0.750.png"));
}

TEST(RenderCli, Mp4CallsFfmpegOnTheFramesInOrder) {
  // A stand-in ffmpeg that notes its arguments and writes its last one: the
  // smallest file that is an MP4's outline (an ftyp and a moov box).
  const fs::path bin = output_dir() / "cli" / "fakebin";
  fs::create_directories(bin);
  {
    std::ofstream f(bin / "ffmpeg");
    f << "#!/bin/sh\necho \"$@\" > \"$(dirname \"$0\")/args\"\nfor last; do :; done\n"
         "printf '\\000\\000\\000\\010ftyp\\000\\000\\000\\010moov' > \"$last\"\n";
  }
  fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
  const fs::path d = fresh_dir("mp4_fake");
  const Result r = render("mp4_fake", "seed --out '" + d.string() + "' --size 64x48 --set protocol.nu_end=0.76 --mp4",
                          "PATH='" + bin.string() + ":/usr/bin:/bin'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(d / "seed.mp4")) << r.out;
  const std::string list = slurp(d / "frames.ffconcat");
  const auto first = list.find("relaxed_0000_nu_0.750.png"), second = list.find("relaxed_0001_nu_0.760.png");
  EXPECT_TRUE(first != std::string::npos && second != std::string::npos && first < second) << list;
  EXPECT_TRUE(has(slurp(bin / "args"), "-f concat")) << slurp(bin / "args");
}

// An MP4 that ffmpeg did not finish is no MP4 (issue 31, item 4): on a full disk
// ffmpeg exited 0 and left a file without its index ("moov atom not found")
// under the final name. A stand-in runs the real ffmpeg and then cuts its output
// short, as the full disk did; another fails outright.
TEST(RenderCli, Mp4CutShortOrFailedIsAnOutputErrorAndNoFile) {
  const std::string real = find_on_path("ffmpeg");
  const fs::path bin = output_dir() / "cli" / "cutbin";
  fs::create_directories(bin);
  for (const bool fails : {false, true}) {
    if (!fails && real.empty()) continue;  // the cut needs a real encode first
    {
      std::ofstream f(bin / "ffmpeg");
      if (fails) f << "#!/bin/sh\necho 'ffmpeg: No space left on device' >&2\nexit 1\n";
      else f << "#!/bin/sh\n'" << real << "' \"$@\" || exit $?\nfor last; do :; done\ntruncate -s 1000 \"$last\"\n";
    }
    fs::permissions(bin / "ffmpeg", fs::perms::owner_all);
    const std::string name = fails ? "mp4_failed" : "mp4_cut";
    const fs::path d = fresh_dir(name);
    const Result r = render(name, "seed --out '" + d.string() + "' --size 64x48 --set protocol.nu_end=0.76 --mp4",
                            "PATH='" + bin.string() + ":/usr/bin:/bin'");
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_FALSE(fs::exists(d / "seed.mp4")) << name;
    EXPECT_TRUE(has(r.err, fails ? "ffmpeg failed (exit 1) making" : "cannot write the MP4 '")) << r.err;
    if (!fails) {
      EXPECT_TRUE(has(r.err, "was cut short")) << r.err;
    }
    EXPECT_TRUE(fs::exists(d / "relaxed_0000_nu_0.750.png"));
    for (const auto& e : fs::directory_iterator(d)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
}

}  // namespace
}  // namespace granular::render::testing
