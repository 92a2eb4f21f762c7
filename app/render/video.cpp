#include "render/video.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "granular/error.hpp"
#include "render/process.hpp"

namespace granular::render {

std::vector<std::string> video_command(const VideoJob& job) {
  if (!job.pattern.empty()) {
    return {job.ffmpeg, "-y", "-loglevel", "error", "-framerate", value_text(1.0 / job.seconds_per_frame), "-i",
            (std::filesystem::path(job.folder) / job.pattern).string(), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v", "libx264", "-pix_fmt", "yuv420p", job.output};
  }
  const std::string list = (std::filesystem::path(job.folder) / "frames.ffconcat").string();
  std::ofstream f(list);
  f << "ffconcat version 1.0\n";
  for (const auto& name : job.frames) f << "file '" << name << "'\nduration " << job.seconds_per_frame << "\n";
  if (!job.frames.empty()) f << "file '" << job.frames.back() << "'\n";  // concat drops the last duration otherwise
  if (!f) throw std::runtime_error("cannot write " + list + ": choose a folder you may write to");
  // At least 25 frames a second: a slide show (0.25 s a picture) repeats each
  // picture, a recording at 30 frames a second keeps every frame.
  const long fps = std::max(25L, std::lround(1.0 / job.seconds_per_frame));
  return {job.ffmpeg, "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", list,
          "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2,fps=" + std::to_string(fps), "-c:v", "libx264", "-pix_fmt", "yuv420p",
          job.output};
}

int encode_video(const VideoJob& job) { return run_program(video_command(job)); }

std::future<int> encode_video_async(const VideoJob& job) { return run_program_async(video_command(job)); }

}  // namespace granular::render
