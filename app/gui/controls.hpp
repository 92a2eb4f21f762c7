// The live parameters' controls, made from the engine's table (live_parameters.hpp):
// a logarithmic slider per value with its unit and the range allowed now, a
// checkbox per toggle. Ctrl+click (or double-click) types a value: it is the value
// typed, in the parameter's own units, applied on Enter and checked by the engine
// like any other (a refusal pauses with the reason). A drag applies on release.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "granular/live_parameters.hpp"

namespace granular::gui {

class LiveControls {
 public:
  using Send = std::function<void(const std::string& key, double value)>;
  using Note = std::function<void(const std::string& key)>;
  // Draws one control per value; `send` gets each committed change, `note` is
  // called after each control is drawn (the app records where it is).
  void draw(const std::vector<LiveValue>& values, const Send& send, const Note& note = {});

 private:
  std::map<std::string, double> editing_;  // the value under the hand, while a control is active
};

}  // namespace granular::gui
