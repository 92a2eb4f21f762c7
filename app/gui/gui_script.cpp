#include "gui/gui_script.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "granular/live_parameters.hpp"

namespace granular::gui {

std::vector<ScriptAction> read_script(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the GUI script " + path);
  std::vector<ScriptAction> actions;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    ScriptAction a;
    if (!(words >> a.verb)) continue;
    auto bad = [&](const char* why) {
      throw std::runtime_error(path + ":" + std::to_string(number) + ": " + why + " in '" + line + "'");
    };
    if (a.verb == "wait" || a.verb == "frames" || a.verb == "until_nu") {
      if (!(words >> a.number) || a.number < 0) bad("expected a non-negative number");
    } else if (a.verb == "key" || a.verb == "screenshot" || a.verb == "fps") {
      if (!(words >> a.name)) bad("expected a name");
    } else if (a.verb == "set") {
      if (!(words >> a.name >> a.number)) bad("expected a parameter's scene key and a number");
      if (a.name != "speed" && !find_live_parameter(a.name)) {
        std::string known = "speed";
        for (const LiveParameter& p : live_parameters()) known += std::string(", ") + p.key;
        bad(("'" + a.name + "' is not a live parameter (" + known + ")").c_str());
      }
    } else if (a.verb != "quit" && a.verb != "record") {
      bad("unknown action (wait, frames, until_nu, key, set, screenshot, fps, record, quit)");
    }
    actions.push_back(a);
  }
  return actions;
}

}  // namespace granular::gui
