#include "gui/output.hpp"

#include <fmt/chrono.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <stdexcept>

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

std::string Recorder::start() {
  const fs::path dir = fresh(output_folder(), "recording-" + timestamp(), "");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot make " + dir.string() + ": " + ec.message());
  folder_ = dir.string();
  mp4_ = folder_ + ".mp4";
  frames_.clear();
  recording_ = true;
  return folder_;
}

void Recorder::add(const render::Image& image) {
  const std::string name = fmt::format("frame_{:05}.png", frames_.size());
  render::write_png((fs::path(folder_) / name).string(), image);
  frames_.push_back(name);
}

std::string Recorder::stop() {
  recording_ = false;
  const std::string ffmpeg = render::find_on_path("ffmpeg");
  if (frames_.empty()) return "no frames were recorded";
  if (ffmpeg.empty())
    return std::to_string(frames_.size()) + " frames saved in " + folder_ +
           " (install ffmpeg, apt-get install ffmpeg, for an MP4)";
  render::VideoJob job{ffmpeg, folder_, frames_, 1.0 / 30.0, mp4_, "frame_%05d.png"};
  encoding_ = render::encode_video_async(job);
  return "making " + mp4_ + " from " + std::to_string(frames_.size()) + " frames...";
}

std::optional<std::string> Recorder::poll() {
  if (!encoding_.valid() || encoding_.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return std::nullopt;
  int rc = -1;
  try {
    rc = encoding_.get();
  } catch (const std::exception& e) {
    return e.what();  // a full disk: no MP4, and the message says where the frames are
  }
  if (rc == 0) return "recorded " + mp4_ + " (" + std::to_string(frames_.size()) + " frames)";
  return "ffmpeg failed (exit " + std::to_string(rc) + "); the frames are in " + folder_;
}

}  // namespace granular::gui
