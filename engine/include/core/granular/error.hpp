// Errors the engine reports to a user. Each message names the value and the fix.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace granular {

// What went wrong, which decides the command line's exit code (README, Exit codes).
enum class ErrorKind {
  Scene = 2,       // invalid scene file, key, value or geometry
  Input = 3,       // unreadable, truncated or corrupt file (CSV, checkpoint)
  Output = 4,      // a file that cannot be written
  Divergence = 5,  // NaN, runaway energy or a grain through a wall during a run
  Relaxation = 6,  // the relaxation threshold was not reached within max_relax_steps
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Error(ErrorKind kind, const std::vector<std::string>& problems);
  ErrorKind kind() const { return kind_; }
  int exit_code() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

// A number as messages quote it, six significant digits ("0.0215", "1e-06"), for
// messages built by concatenation; fmt::format's "{:.6g}" is the same text.
std::string value_text(double v);
inline std::string value_text(long long v) { return std::to_string(v); }

}  // namespace granular
