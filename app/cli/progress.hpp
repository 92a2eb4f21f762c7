// Progress of a sweep on stderr: a bar over the nu range [nu_start, nu_end] with the
// current nu, Z of the last relaxed state, rows written and steps per second.
// Redrawn in place (\r) when stderr is a terminal, otherwise one plain line per
// recorded relaxed state (and one for the unrecorded approach to nu_start), so that
// a log file stays readable.
#pragma once

#include <chrono>

namespace granular {
class Experiment;
}

namespace granular::app {

class Progress {
 public:
  // enabled = false (--quiet) makes every call a no-op.
  Progress(bool enabled, const Experiment& e);
  // After each slice. `relaxed_nu` is nu of the relaxed state the slice ended at
  // (NaN: it ended inside a relaxation); `recorded` says that state gave a row (the
  // approach to nu_start gives none); `z` is Z of the last row (negative: none yet).
  void update(const Experiment& e, long long rows_written, double z, double relaxed_nu, bool recorded);
  // Ends the bar's line (terminal) before other messages are printed.
  void finish();

 private:
  double steps_per_second(long long steps);

  bool enabled_, tty_;
  bool line_open_ = false, approach_said_ = false;
  double nu_start_, nu_end_;
  long long first_step_;
  std::chrono::steady_clock::time_point t0_, last_draw_;
};

}  // namespace granular::app
