// The GUI under Xvfb: starts on the seed scene, runs, takes scripted input,
// screenshots itself and closes cleanly. The screenshot must show grains,
// force-coloured contacts and the control panel.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/colormap.hpp"
#include "render/png_io.hpp"

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(GuiSmoke, RunsScriptedSessionAndShowsGrainsContactsAndPanel) {
  if (run("command -v xvfb-run >/dev/null 2>&1") != 0) GTEST_SKIP() << "xvfb-run missing: bash .ci/deps installs it";
  const fs::path dir = fs::path(GRANULAR_GUI_TEST_OUTPUT);
  fs::create_directories(dir);
  fs::remove(dir / "gui_smoke.png");
  // A private config folder: the test neither reads nor overwrites the user's.
  const std::string cmd = "cd '" + dir.string() + "' && XDG_CONFIG_HOME='" + dir.string() +
                          "/config' timeout 120 xvfb-run -a -s '-screen 0 1600x900x24' '" GRANULAR_BINARY
                          "' gui seed --script '" GRANULAR_GUI_SCRIPT "' > gui.log 2>&1";
  ASSERT_EQ(run(cmd), 0) << "see " << (dir / "gui.log").string();
  ASSERT_TRUE(fs::exists(dir / "gui_smoke.png"));
  const granular::render::Image img = granular::render::read_png((dir / "gui_smoke.png").string());
  ASSERT_GT(img.width, 800);
  ASSERT_GT(img.height, 400);

  // Grains: greys brighter than the cell, in the drawing area left of the panel.
  // Contacts: colours of the viridis map that are not greys. Panel: ImGui's dark
  // window background on the right.
  const auto& viridis = granular::render::colormap("viridis").entries();
  auto near_viridis = [&](const std::uint8_t* p) {
    if (std::abs(p[0] - p[1]) + std::abs(p[1] - p[2]) < 30) return false;  // greys are grains and text
    for (const auto& c : viridis)
      if (std::abs(p[0] - c.r) + std::abs(p[1] - c.g) + std::abs(p[2] - c.b) <= 6) return true;
    return false;
  };
  long grain = 0, contact = 0, panel = 0;
  const int panel_x = img.width - 430;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const auto* p = img.pixel(x, y);
      if (x < panel_x) {
        // Grains are drawn grey and a little translucent over the dark cell.
        const bool grey = std::abs(p[0] - p[1]) <= 12 && std::abs(p[1] - p[2]) <= 14;
        if (grey && p[1] >= 55 && p[1] <= 140) ++grain;
        if (near_viridis(p)) ++contact;
      } else if (p[0] < 40 && p[1] < 40 && p[2] < 45) {
        ++panel;
      }
    }
  EXPECT_GT(grain, 5000) << "no grains drawn";
  EXPECT_GT(contact, 50) << "no force-coloured contacts drawn";
  EXPECT_GT(panel, 430L * img.height / 4) << "no control panel";
}

}  // namespace
