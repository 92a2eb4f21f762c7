// Running another program (ffmpeg, ffprobe): one runner for every caller, no shell
// (arguments go as they are, so a path with a quote or a space is safe).
#pragma once

#include <future>
#include <string>
#include <vector>

namespace granular::render {

// The full path of `program` on PATH, or "" when there is none.
std::string find_on_path(const std::string& program);

// Runs argv[0] with its arguments and waits; the exit status, or -1 when it could
// not start or did not exit normally.
int run_program(const std::vector<std::string>& argv);

// The same on another thread, for a caller that must not wait (the GUI thread).
std::future<int> run_program_async(std::vector<std::string> argv);

}  // namespace granular::render
