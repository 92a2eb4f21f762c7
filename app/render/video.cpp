#include "render/video.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "granular/atomic_file.hpp"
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
  std::ostringstream f;
  f << "ffconcat version 1.0\n";
  for (const auto& name : job.frames) f << "file '" << name << "'\nduration " << job.seconds_per_frame << "\n";
  if (!job.frames.empty()) f << "file '" << job.frames.back() << "'\n";  // concat drops the last duration otherwise
  write_file_atomically(list, f.str(), "choose a folder you may write to, or free some disk space", "the frame list");
  // At least 25 frames a second: a slide show (0.25 s a picture) repeats each
  // picture, a recording at 30 frames a second keeps every frame.
  const long fps = std::max(25L, std::lround(1.0 / job.seconds_per_frame));
  return {job.ffmpeg, "-y", "-loglevel", "error", "-f", "concat", "-safe", "0", "-i", list,
          "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2,fps=" + std::to_string(fps), "-c:v", "libx264", "-pix_fmt", "yuv420p",
          job.output};
}

namespace {

// "" when `path` is an MP4 whose top-level boxes tile the file exactly and include
// the index (moov), else what is wrong. On a full disk ffmpeg 5 can exit 0 having
// written the media data but not the moov box that ffmpeg's readers need.
std::string mp4_problem(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return "ffmpeg wrote no file";
  f.seekg(0, std::ios::end);
  const std::uint64_t size = static_cast<std::uint64_t>(f.tellg());
  f.seekg(0);
  std::uint64_t at = 0;
  bool moov = false;
  while (at < size) {
    unsigned char h[16];
    f.seekg(static_cast<std::streamoff>(at));
    if (size - at < 8 || !f.read(reinterpret_cast<char*>(h), 8)) return "the file ends inside a box header";
    std::uint64_t box = 0;
    for (int k = 0; k < 4; ++k) box = box << 8 | h[k];
    const std::string type(reinterpret_cast<const char*>(h + 4), 4);
    if (box == 1) {
      if (size - at < 16 || !f.read(reinterpret_cast<char*>(h + 8), 8)) return "the file ends inside a box header";
      box = 0;
      for (int k = 8; k < 16; ++k) box = box << 8 | h[k];
    } else if (box == 0) {
      box = size - at;  // to the end of the file
    }
    if (box < 8 || box > size - at) return "its '" + type + "' box runs past the end of the file (it was cut short)";
    moov = moov || type == "moov";
    at += box;
  }
  return moov ? "" : "it has no index (no moov box): the file was cut short";
}

}  // namespace

void keep_whole_mp4(const std::string& written, const std::string& output, const std::string& hint) {
  const std::string why = mp4_problem(written);
  if (!why.empty()) {
    std::error_code ec;
    std::filesystem::remove(written, ec);
    throw Error(ErrorKind::Output, "cannot write the MP4 '" + output + "': ffmpeg ended without error, but " + why +
                                       " (is the disk full?); " + hint + ".");
  }
  replace_with(written, output, hint, "the MP4");
}

int encode_video(const VideoJob& job) {
  // ffmpeg writes beside the MP4; only a whole file is renamed into place.
  VideoJob aside = job;
  aside.output = temporary_path_beside(job.output);
  std::vector<std::string> argv = video_command(aside);
  argv.insert(argv.end() - 1, {"-f", "mp4"});  // the temporary's name does not say the format
  const int rc = run_program(argv);
  if (rc != 0) {
    std::error_code ec;
    std::filesystem::remove(aside.output, ec);
    return rc;
  }
  keep_whole_mp4(aside.output, job.output, "the frames are still in " + job.folder);
  return 0;
}

std::vector<std::string> stream_command(const std::string& ffmpeg, int width, int height, double fps,
                                        const std::string& output) {
  // ultrafast on one thread: the encoder shares two cores with the engine and
  // the window, and must never be what slows them.
  return {ffmpeg, "-y", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "bgra", "-s",
          std::to_string(width) + "x" + std::to_string(height), "-framerate", value_text(fps), "-i", "-",
          "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-preset", "ultrafast", "-threads", "1",
          "-pix_fmt", "yuv420p", "-f", "mp4", output};
}

}  // namespace granular::render
