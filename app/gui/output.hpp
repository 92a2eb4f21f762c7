// Where the GUI puts what it makes: one folder, $GRANULAR_OUTPUT_DIR or
// ~/granular (README, GUI), made when first needed. Screenshots are
// granular-YYYYmmdd-HHMMSS.png there, recordings recording-YYYYmmdd-HHMMSS.mp4
// (Recorder). Every message names the full path.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "render/png_io.hpp"
#include "render/process.hpp"

namespace granular::gui {

// The folder's absolute path, made if missing; throws std::runtime_error naming
// why it cannot be.
std::string output_folder();

// Saves a screenshot; returns its absolute path. Throws std::runtime_error.
std::string save_screenshot(const render::Image& image);
// A fresh path without extension for an exported frame: FOLDER/frame-TIMESTAMP,
// none of whose .xyz/.vtp/.dump/.csv exists.
std::string frame_base();

// A recording: the window's pictures timed to the wall clock and piped to ffmpeg
// as they come (render::stream_command), on a thread of its own, so the window
// never waits for an encoder and no frame goes to disk (#30 item 6: PNG frames
// written on the window's thread took it from 31 to 6 frames a second, a 6.7 s
// recording became a 1.2 s video played at 30, and 42 MB of frames stayed).
// The video runs at kFps; each picture stands for every video frame whose time
// has come since the one before, so a window drawing 9 frames a second still
// gives a video that plays at the speed it was recorded. Without ffmpeg the
// pictures go to a folder as PNGs, and the message says how to get an MP4.
class Recorder {
 public:
  static constexpr double kFps = 30.0;
  Recorder() = default;
  ~Recorder();  // a recording still going is stopped and its encoder waited for
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  bool recording() const { return recording_; }
  long long frames() const { return frames_; }  // video frames so far
  // Starts a recording of pictures width x height; what it makes (the MP4's
  // path, or the PNG folder's). Throws std::runtime_error.
  std::string start(int width, int height);
  // A picture is due: the wall clock has passed the next video frame's time.
  bool due() const;
  // The window's picture now. Another size than the first is cut or padded to it.
  void add(render::BgraPicture picture);
  // Stops; returns what happens next ("making PATH...", or where the PNGs are).
  std::string stop();
  // A message once, when the MP4 is whole (or could not be made), else nothing.
  std::optional<std::string> poll();
  bool encoding() const { return thread_.joinable(); }
  // Waits for the encoding to end (quitting); its message ("" when none was under way).
  std::string finish();

 private:
  struct Picture {
    std::shared_ptr<const render::BgraPicture> image;
    long long repeat = 1;  // video frames it stands for
  };
  void write_loop();
  std::string result();  // after the thread ended: the message

  bool recording_ = false;
  std::string mp4_, folder_;  // one of them: the MP4 made, or the PNG folder (no ffmpeg)
  std::string written_;       // the MP4 ffmpeg writes aside
  int width_ = 0, height_ = 0;
  std::chrono::steady_clock::time_point start_;
  long long frames_ = 0;
  std::shared_ptr<const render::BgraPicture> last_;
  std::unique_ptr<render::PipeProcess> ffmpeg_;
  // Between this thread and the writer.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Picture> queue_;
  bool closed_ = false;
  bool done_ = false;    // the writer has ended (ffmpeg with it)
  bool failed_ = false;  // ffmpeg stopped reading (the writer's own)
  int status_ = 0;       // ffmpeg's exit status
  long long pictures_ = 0;  // PNGs written (no ffmpeg)
  std::string error_;    // a PNG that could not be written
  std::thread thread_;
};

}  // namespace granular::gui
