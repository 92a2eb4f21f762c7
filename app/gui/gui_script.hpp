// Scripted input for the GUI, so that a smoke test under Xvfb can drive it like a
// user: one action per line, '#' comments.
//   wait SECONDS          let the program run
//   frames N              let N frames pass
//   key NAME              press a shortcut: space (play/pause), s (single step), r (reset), p (screenshot)
//   set KEY VALUE         set a live parameter by its scene key (live_parameters.hpp),
//                         e.g. contact.gamma_n, or speed (the real-time factor; 0: max)
//   until_nu NU           let the program run until the sweep's nu reaches NU
//   screenshot PATH       save the window as PNG
//   fps PATH              write the median frame time and rate since the last fps (CSV) to PATH
//   record                start or stop a recording, as the Record button
//   quit                  close the window, as the user would
#pragma once

#include <string>
#include <vector>

namespace granular::gui {

struct ScriptAction {
  std::string verb, name, value;
  double number = 0;
};

// Throws std::runtime_error naming the line for a malformed script.
std::vector<ScriptAction> read_script(const std::string& path);

}  // namespace granular::gui
