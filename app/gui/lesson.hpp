// Lesson mode: four short chapters for a class, each naming the one observable
// to watch, chosen by the state on screen (not by how far the lesson has got), so
// that decompressing and compressing again walk them back and forth:
//   1 loose      compressing, the newest state at rest has no rigid backbone
//   2 jamming    the engine holds at the onset (command::Lesson): the first rigid
//                state of this compression pass, or the edge of rigidity the
//                finder bisects down to from it
//   3 rigid      compressing past the onset, the backbone rigid
//   4 rigid means G > 0   decompressing: G, which the Mechanics measure at each
//                state, falls to 0 as the packing comes down through nu_J
// Each chapter has a line of the numbers it talks about, of the newest state at
// rest, so its words never disagree with the screen. The engine holds each state
// at rest for the lesson's pace (seconds per state) and the chapter says so.
#pragma once

#include <string>

#include "granular/simulation_thread.hpp"

namespace granular::gui {

enum class Watch { Z, ZRattlerFree, Pressure, Shear };

struct Chapter {
  int number = 1;  // 1 loose, 2 jamming, 3 rigid, 4 rigid means G > 0 (decompressing)
  const char* title = "";
  const char* text = "";
  Watch watch = Watch::Z;
  std::string now;  // the numbers of the state the text is about ("" before any)
};

class Lesson {
 public:
  // Follows the frame: its rows, its direction, the engine's hold and edge.
  void update(const LiveStatus& status);
  Chapter chapter() const { return chapter_; }
  // The note for the drawing while the onset pause holds ("" otherwise).
  const std::string& annotation() const { return annotation_; }
  // Every chapter's words, for a text box as tall as the longest (no control
  // below it moves when the chapter changes).
  static std::vector<const char*> texts();

  void restart();  // a new scene: from chapter 1

 private:
  Chapter chapter_ = first();
  std::string annotation_;
  static Chapter first();
};

}  // namespace granular::gui
