// Running another program (ffmpeg, ffprobe): one runner for every caller, no shell
// (arguments go as they are, so a path with a quote or a space is safe).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace granular::render {

// The full path of `program` on PATH, or "" when there is none.
std::string find_on_path(const std::string& program);

// Runs argv[0] with its arguments and waits; the exit status, or -1 when it could
// not start or did not exit normally.
int run_program(const std::vector<std::string>& argv);

// A program fed on its standard input (ffmpeg reading raw frames): started by
// the constructor, written to by one thread, ended by finish().
class PipeProcess {
 public:
  explicit PipeProcess(const std::vector<std::string>& argv);  // throws std::runtime_error
  ~PipeProcess();  // finish() if not done
  PipeProcess(const PipeProcess&) = delete;
  PipeProcess& operator=(const PipeProcess&) = delete;
  // All of it, or false once the program has stopped reading (it exited).
  bool write(const void* data, std::size_t size);
  // Closes its input and waits: the exit status, or -1 as run_program.
  int finish();

 private:
  int fd_ = -1;
  int pid_ = -1;
  int status_ = -1;
};

}  // namespace granular::render
