// The live parameters' controls, made from the engine's table (live_parameters.hpp):
// a logarithmic slider per value (log_slider) with its unit and the range allowed now, a
// checkbox per toggle. Ctrl+click (or double-click) types a value: it is the value
// typed, in the parameter's own units, applied on Enter and checked by the engine
// like any other (a refusal pauses with the reason). A drag applies on release.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "granular/live_parameters.hpp"

namespace granular::gui {

// A slider whose position is log10(value) over the whole track, ends included,
// showing `text`; Ctrl+click types the value itself (in its own units, not its
// logarithm). ImGui's own logarithmic flag takes its smallest value from the
// display format's precision ("%.4g": 1e-4), so everything below that sat at
// the left end and 1e-14 ... 1e-4 could only be typed (#30 item 1). Returns true
// when the value changed; the item is the slider (IsItemActive and the like).
// lo > 0 and hi > lo, else a plain linear slider.
bool log_slider(const char* label, double* value, double lo, double hi, const std::string& text);

class LiveControls {
 public:
  using Send = std::function<void(const std::string& key, double value)>;
  using Note = std::function<void(const std::string& key)>;
  // Draws one control per value; `send` gets each committed change, `note` is
  // called after each control is drawn (the app records where it is).
  void draw(const std::vector<LiveValue>& values, const Send& send, const Note& note = {});
  // Each slider's frame (the track, without its label) as last drawn: x, y, w, h
  // in screen pixels, for the X-event tests that drag along it.
  const std::map<std::string, std::array<float, 4>>& frames() const { return frames_; }

 private:
  std::map<std::string, std::array<float, 4>> frames_;
  std::map<std::string, double> editing_;  // the value under the hand, while a control is active
};

}  // namespace granular::gui
