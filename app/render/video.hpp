// PNG frames to an MP4 with ffmpeg: the one recipe `granular render --mp4` and the
// GUI's recorder share.
#pragma once

#include <future>
#include <string>
#include <vector>

namespace granular::render {

struct VideoJob {
  std::string ffmpeg;               // full path (find_on_path("ffmpeg"))
  std::string folder;               // where the frames are
  std::vector<std::string> frames;  // file names in the folder, in order
  double seconds_per_frame = 0.25;
  std::string output;               // the .mp4
  // Frames numbered by a printf pattern (frame_%05d.png) from 0: every one becomes
  // one video frame at 1 / seconds_per_frame (a recording). Empty: the frames
  // list is shown as a slide show, each picture seconds_per_frame long.
  std::string pattern;
};

// Writes folder/frames.ffconcat and the argv that encodes it (H.264, yuv420p, even
// sizes, at least 25 frames a second). Throws granular::Error(Output) when the list
// cannot be written.
std::vector<std::string> video_command(const VideoJob& job);

// Runs the encoding beside the MP4 and renames a whole file into place; ffmpeg's
// exit status (0: the MP4 is there). Throws granular::Error(Output) when ffmpeg
// ends well but the file is not whole (a full disk), or cannot be put in place.
int encode_video(const VideoJob& job);
std::future<int> encode_video_async(const VideoJob& job);

}  // namespace granular::render
