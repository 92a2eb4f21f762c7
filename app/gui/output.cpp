#include "gui/output.hpp"

#include <fmt/chrono.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "granular/atomic_file.hpp"
#include "render/process.hpp"
#include "render/video.hpp"

namespace granular::gui {
namespace {

namespace fs = std::filesystem;

std::string timestamp() {
  return fmt::format("{:%Y%m%d-%H%M%S}", fmt::localtime(std::time(nullptr)));
}

// base + ext, or base-2 + ext, ... : never over an earlier file.
fs::path fresh(const fs::path& dir, const std::string& base, const std::string& ext) {
  fs::path p = dir / (base + ext);
  for (int k = 2; fs::exists(p); ++k) p = dir / (base + "-" + std::to_string(k) + ext);
  return p;
}

}  // namespace

std::string output_folder() {
  fs::path dir;
  if (const char* env = std::getenv("GRANULAR_OUTPUT_DIR"); env && *env) dir = env;
  else if (const char* home = std::getenv("HOME"); home && *home) dir = fs::path(home) / "granular";
  else dir = fs::current_path() / "granular";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec))
    throw std::runtime_error("cannot make the output folder " + dir.string() +
                             (ec ? " (" + ec.message() + ")" : "") + "; set GRANULAR_OUTPUT_DIR to a folder you may write to");
  return fs::absolute(dir).lexically_normal().string();
}

std::string save_screenshot(const render::Image& image) {
  const fs::path path = fresh(output_folder(), "granular-" + timestamp(), ".png");
  render::write_png(path.string(), image);
  return path.string();
}

std::string frame_base() {
  const std::string dir = output_folder(), base = "frame-" + timestamp();
  for (int k = 1;; ++k) {
    const fs::path p = fs::path(dir) / (k == 1 ? base : base + "-" + std::to_string(k));
    bool taken = false;
    for (const char* ext : {".xyz", ".vtp", ".dump", ".csv"}) taken = taken || fs::exists(p.string() + ext);
    if (!taken) return p.string();
  }
}

Recorder::~Recorder() { finish(); }

std::string Recorder::start(int width, int height) {
  if (width <= 0 || height <= 0) throw std::runtime_error("nothing to record: the window has no size");
  if (thread_.joinable()) finish();  // one writer, one ffmpeg at a time (the caller says the last one's message)
  const std::string dir = output_folder(), base = "recording-" + timestamp();
  const std::string ffmpeg = render::find_on_path("ffmpeg");
  mp4_.clear(), folder_.clear(), written_.clear();
  if (!ffmpeg.empty()) {
    mp4_ = fresh(dir, base, ".mp4").string();
    written_ = temporary_path_beside(mp4_);
    ffmpeg_ = std::make_unique<render::PipeProcess>(render::stream_command(ffmpeg, width, height, kFps, written_));
  } else {
    const fs::path folder = fresh(dir, base, "");
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) throw std::runtime_error("cannot make " + folder.string() + ": " + ec.message());
    folder_ = folder.string();
  }
  width_ = width, height_ = height;
  frames_ = 0, pictures_ = 0;
  last_.reset();
  queue_.clear();
  closed_ = failed_ = done_ = false;
  status_ = 0;
  error_.clear();
  start_ = std::chrono::steady_clock::now();
  recording_ = true;
  thread_ = std::thread(&Recorder::write_loop, this);
  return mp4_.empty() ? folder_ : mp4_;
}

bool Recorder::due() const {
  if (!recording_) return false;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  return t * kFps >= static_cast<double>(frames_);
}

void Recorder::add(render::BgraPicture image) {
  if (!recording_) return;
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long long due_total = static_cast<long long>(std::floor(t * kFps)) + 1;
  if (due_total <= frames_) return;
  auto picture = std::make_shared<const render::BgraPicture>(std::move(image));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // An encoder behind by more than a few pictures: this one is left out, and
    // the next stands for its video frames too (the timing holds; memory stays
    // a few pictures).
    if (queue_.size() >= 4) return;
    queue_.push_back({picture, due_total - frames_});
  }
  wake_.notify_one();
  frames_ = due_total;
  last_ = std::move(picture);
}

std::string Recorder::stop() {
  if (!recording_) return "not recording";
  recording_ = false;
  // The last picture stands until the moment of Stop.
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const long long due_total = static_cast<long long>(std::floor(t * kFps));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_ && due_total > frames_) queue_.push_back({last_, due_total - frames_}), frames_ = due_total;
    closed_ = true;
  }
  wake_.notify_one();
  if (frames_ == 0) return "no frames were recorded";
  if (!mp4_.empty())
    return fmt::format("making {} ({:.1f} s at {:.0f} frames a second)...", mp4_, static_cast<double>(frames_) / kFps,
                       kFps);
  return "saving the pictures in " + folder_ + "...";
}

void Recorder::write_loop() {
  std::vector<std::uint8_t> rows(static_cast<std::size_t>(width_) * height_ * 4);
  for (;;) {
    Picture p;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return closed_ || !queue_.empty(); });
      if (queue_.empty()) break;  // closed and drained
      p = std::move(queue_.front());
      queue_.pop_front();
    }
    const render::BgraPicture& img = *p.image;
    if (!ffmpeg_) {
      try {
        render::write_png((fs::path(folder_) / fmt::format("frame_{:05}.png", pictures_)).string(), render::to_image(img));
        ++pictures_;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (error_.empty()) error_ = e.what();
      }
      continue;
    }
    if (failed_) continue;  // ffmpeg is gone: drain, then say so
    // Top row first, at the first picture's size: cut or padded (the window's
    // background colour) from the top left.
    for (int y = 0; y < height_; ++y) {
      std::uint8_t* row = &rows[static_cast<std::size_t>(y) * width_ * 4];
      const int copy = y < img.height ? std::min(width_, img.width) : 0;
      if (copy > 0)
        std::copy_n(&img.bgra[static_cast<std::size_t>(img.height - 1 - y) * img.width * 4], copy * 4, row);
      for (int x = copy; x < width_; ++x) row[4 * x] = 28, row[4 * x + 1] = 24, row[4 * x + 2] = 24, row[4 * x + 3] = 255;
    }
    for (long long k = 0; k < p.repeat && !failed_; ++k) failed_ = !ffmpeg_->write(rows.data(), rows.size());
  }
  if (ffmpeg_) status_ = ffmpeg_->finish(), ffmpeg_.reset();
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = true;
}

std::string Recorder::result() {
  if (!mp4_.empty()) {
    if (failed_ || status_ != 0) {
      std::error_code ec;
      fs::remove(written_, ec);
      return fmt::format("ffmpeg failed (exit {}): no MP4 was made", status_);
    }
    if (frames_ == 0) {
      std::error_code ec;
      fs::remove(written_, ec);
      return "";
    }
    try {
      render::keep_whole_mp4(written_, mp4_, "nothing else was written");
    } catch (const std::exception& e) {
      return e.what();  // a full disk
    }
    return fmt::format("recorded {} ({} frames, {:.1f} s at {:.0f} frames a second)", mp4_, frames_,
                       static_cast<double>(frames_) / kFps, kFps);
  }
  if (!error_.empty()) return "the recording stopped short: " + error_;
  return fmt::format("{} pictures saved in {} (install ffmpeg, apt-get install ffmpeg, for an MP4)", pictures_, folder_);
}

std::optional<std::string> Recorder::poll() {
  if (recording_ || !thread_.joinable()) return std::nullopt;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!done_) return std::nullopt;  // the writer drains the queue, then ffmpeg flushes
  }
  thread_.join();
  std::string message = result();
  if (message.empty()) return std::nullopt;
  return message;
}

std::string Recorder::finish() {
  if (recording_) stop();
  if (!thread_.joinable()) return "";
  thread_.join();
  return result();
}

}  // namespace granular::gui
