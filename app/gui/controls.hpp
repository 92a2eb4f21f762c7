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
// lo > 0 and hi > lo, else a plain linear slider. `refused` (if given) gets,
// as the input box closes, what was typed when it dropped some of it (below);
// the value is then left as it was and false returned.
bool log_slider(const char* label, double* value, double lo, double hi, const std::string& text,
                std::string* refused = nullptr);

// Every slider here draws its number beside its grab, never under it (#30 item
// 11: on a narrow track the grab sat on the number): in the wider free side of the
// track, without its unit when the whole does not fit there, over the middle only
// when neither does. Where each was drawn in this frame, by its visible label, for
// the X-event tests: the track, the grab and the number's box (x, y, w, h), and
// the text shown.
struct SliderPlace {
  std::array<float, 4> frame{}, grab{}, text{};
  std::string shown;
};
std::map<std::string, SliderPlace>& slider_places();  // the app clears it each frame

// A slider typed into (Ctrl+click) keeps only a number's characters: ImGui drops
// any other as it is typed, so "abc" and Enter left the value as it was without a
// word (#30 item 14). watch_typing just before the slider `label` is drawn keeps
// what is typed into its input box while it is open; typed_refusal just after
// it returns, in the frame the box closes, what was typed if some of it was
// dropped (the entry is then not to be applied), else "".
void watch_typing(const char* label);
std::string typed_refusal(const char* label);
// The sentence the message box shows for it: the control, what was typed, what it takes.
std::string refusal_text(const std::string& control, const std::string& typed, double lo, double hi,
                         const std::string& unit);

class LiveControls {
 public:
  using Send = std::function<void(const std::string& key, double value)>;
  using Note = std::function<void(const std::string& key)>;
  using Refuse = std::function<void(const std::string& message)>;
  // Draws one control per value; `send` gets each committed change, `note` is
  // called after each control is drawn (the app records where it is), `refuse`
  // with a sentence when typed text was not a number (refusal_text).
  void draw(const std::vector<LiveValue>& values, const Send& send, const Note& note = {},
            const Refuse& refuse = {});
  // A narrow panel (a compact window) puts each label above its slider, which
  // then takes the panel's width: beside it a 125-pixel track had no room for its
  // number on either side of the grab.
  void set_labels_above(bool above) { labels_above_ = above; }
  // Each slider's frame (the track, without its label) as last drawn: x, y, w, h
  // in screen pixels, for the X-event tests that drag along it.
  const std::map<std::string, std::array<float, 4>>& frames() const { return frames_; }

 private:
  std::map<std::string, std::array<float, 4>> frames_;
  std::map<std::string, double> editing_;  // the value under the hand, while a control is active
  bool labels_above_ = false;
};

}  // namespace granular::gui
