// Lesson mode: four short chapters for a class, following the packing as it is
// compressed (loose, jamming, rigid) and then decompressed ("rigid means G > 0":
// the shear modulus the Mechanics section measures falls to 0 as the packing
// comes down to nu_J), each naming the one observable to watch, and a note on
// the drawing while the engine holds at the first state whose backbone is rigid
// (the engine's own pause, command::Lesson, so it stops at that very
// state however fast the sweep runs).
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
  std::string now;  // chapter 4: what the measured G says at the latest states ("" before any)
};

class Lesson {
 public:
  // Follows the frame's rows and the engine's pause at rigidity.
  void update(const LiveStatus& status);
  Chapter chapter() const;
  // The note for the drawing while the onset pause holds ("" otherwise).
  const std::string& annotation() const { return annotation_; }

  void restart();  // a new scene: from chapter 1

 private:
  std::size_t rows_seen_ = 0;
  bool rigid_ = false;        // a rigid backbone has been seen at rest
  bool beyond_ = false;       // and the sweep went on past it
  bool decompressing_ = false;  // after that, the last state recorded was one decompressed
  bool periodic_ = false;
  std::string now_;
  double onset_nu_ = 0.0;
  std::string annotation_;
};

}  // namespace granular::gui
