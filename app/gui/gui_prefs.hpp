// What the GUI remembers between runs: window size and the last scene. Kept in
// $XDG_CONFIG_HOME/granular/ (or ~/.config/granular/) with ImGui's imgui.ini,
// which holds the panel layout.
#pragma once

#include <string>

namespace granular::gui {

struct Preferences {
  int window_width = 1600, window_height = 900;
  std::string last_scene = "seed";  // a preset name or a scene file path
  std::string plots = "auto";        // where the plots go: auto, panel, under, beside (layout.hpp)
};

std::string config_dir();  // created if missing; empty if it cannot be
Preferences load_preferences();
void save_preferences(const Preferences& p);  // atomic: written aside, then renamed

}  // namespace granular::gui
