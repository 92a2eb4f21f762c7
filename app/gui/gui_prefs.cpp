#include "gui/gui_prefs.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <toml++/toml.h>

#include "granular/atomic_file.hpp"
#include "granular/error.hpp"
#include "granular/toml_guard.hpp"
#include "gui/layout.hpp"

namespace granular::gui {

std::string config_dir() {
  std::filesystem::path dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) dir = xdg;
  else if (const char* home = std::getenv("HOME"); home && *home) dir = std::filesystem::path(home) / ".config";
  else return {};
  dir /= "granular";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return ec ? std::string() : dir.string();
}

Preferences load_preferences() {
  Preferences p;
  const std::string dir = config_dir();
  if (dir.empty()) return p;
  try {
    std::ifstream in(dir + "/gui.toml", std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in || toml_guard_problem(text, "gui.toml")) return p;  // the defaults, as for a missing file
    const toml::table t = toml::parse(text);
    p.window_width = t["window_width"].value_or(p.window_width);
    p.window_height = t["window_height"].value_or(p.window_height);
    p.last_scene = t["last_scene"].value_or(p.last_scene);
    p.plots = t["plots"].value_or(p.plots);
  } catch (const std::exception&) {
    // Missing or unreadable preferences: start from the defaults, say nothing.
  }
  if (p.window_width < 320 || p.window_width > 16384) p.window_width = 1600;
  if (p.window_height < 240 || p.window_height > 16384) p.window_height = 900;
  if (!enum_from_name<PlotPlace>(p.plots)) p.plots = "auto";
  return p;
}

void save_preferences(const Preferences& p) {
  const std::string dir = config_dir();
  if (dir.empty()) return;
  toml::table t{{"window_width", p.window_width}, {"window_height", p.window_height}, {"last_scene", p.last_scene},
                 {"plots", p.plots}};
  std::ostringstream text;
  text << t << '\n';
  try {
    write_file_atomically(dir + "/gui.toml", text.str(), "");
  } catch (const Error&) {
    // Preferences that cannot be kept are not worth a message at quit; the next
    // start uses the defaults.
  }
}

}  // namespace granular::gui
