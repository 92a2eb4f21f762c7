// The live experiment in a window: GLFW + Dear ImGui + the shared renderer,
// with the engine on its own thread (granular/simulation_thread.hpp).
#pragma once

#include <string>
#include <vector>

namespace granular::gui {

struct GuiOptions {
  std::string scene;                   // preset name or TOML path; empty: the last one used
  std::vector<std::string> overrides;  // --set key=value
  std::string script;                  // scripted input (gui_script.hpp), for tests
  bool start_paused = false;
  bool lesson = false;                 // lesson mode from the start (--lesson)
  double lesson_pace = 3.0;            // seconds each state at rest stays on screen in the lesson (--lesson-pace)
  std::string ensemble;                // an ensemble's folder to show (--ensemble DIR)
};

// Returned when no window can be opened (no display): the caller falls back to
// headless rendering.
inline constexpr int kNoDisplay = -1;

int run_gui(const GuiOptions& options);

}  // namespace granular::gui
