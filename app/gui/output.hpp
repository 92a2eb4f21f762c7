// Where the GUI puts what it makes: one folder, $GRANULAR_OUTPUT_DIR or
// ~/granular (README, GUI), made when first needed. Screenshots are
// granular-YYYYmmdd-HHMMSS.png there; a recording is a folder of PNG frames made
// into an MP4 by ffmpeg on another thread (render/video.hpp), so the window never
// waits for it. Every message names the full path.
#pragma once

#include <future>
#include <optional>
#include <string>
#include <vector>

#include "render/png_io.hpp"

namespace granular::gui {

// The folder's absolute path, made if missing; throws std::runtime_error naming
// why it cannot be.
std::string output_folder();

// Saves a screenshot; returns its absolute path. Throws std::runtime_error.
std::string save_screenshot(const render::Image& image);
// A fresh path without extension for an exported frame: FOLDER/frame-TIMESTAMP,
// none of whose .xyz/.vtp/.dump/.csv exists.
std::string frame_base();

class Recorder {
 public:
  bool recording() const { return recording_; }
  int frames() const { return static_cast<int>(frames_.size()); }
  const std::string& folder() const { return folder_; }
  // Starts a recording; returns the folder (throws std::runtime_error).
  std::string start();
  void add(const render::Image& image);  // throws std::runtime_error
  // Stops; returns what happens next ("encoding ... to PATH" or where the frames are).
  std::string stop();
  // A message once the MP4 is done (or failed), else nothing.
  std::optional<std::string> poll();
  bool encoding() const { return encoding_.valid(); }

 private:
  bool recording_ = false;
  std::string folder_, mp4_;
  std::vector<std::string> frames_;
  std::future<int> encoding_;
};

}  // namespace granular::gui
