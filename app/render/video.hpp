// PNG frames to an MP4 with ffmpeg: the one recipe `granular render --mp4` and the
// GUI's recorder share.
#pragma once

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

// The argv of an ffmpeg that reads raw BGRA frames (top row first) of width x height on its
// standard input, `fps` a second, and writes an H.264 MP4 (the GUI's recorder:
// no frame ever goes to disk). `output` has no .mp4 (a temporary): the format is
// named.
std::vector<std::string> stream_command(const std::string& ffmpeg, int width, int height, double fps,
                                        const std::string& output);

// Renames `written`, the MP4 ffmpeg made aside, to `output` once it is whole;
// else removes it and throws granular::Error(Output) saying why, with `hint`.
void keep_whole_mp4(const std::string& written, const std::string& output, const std::string& hint);

}  // namespace granular::render
