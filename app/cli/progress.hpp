// Progress of a sweep on stderr: a bar over the nu range [nu_start, nu_end] with the
// current nu, Z of the last relaxed state, rows written and steps per second.
// Redrawn in place (\r) when stderr is a terminal, otherwise one plain line per
// recorded relaxed state (and one for the unrecorded approach to nu_start), so that
// a log file stays readable.
#pragma once

#include <chrono>
#include <string>

namespace granular {
class Experiment;
}

namespace granular::app {

// The progress bar both displays draw (a sweep's, Progress; an ensemble's,
// EnsembleProgress): `width` cells, '#' for the part done and '.' for the rest.
std::string progress_bar(double fraction, int width);

// One line of stderr redrawn in place on a terminal (\r, the text, erase to the
// end of the line), which other messages must end or clear first.
class StatusLine {
 public:
  StatusLine();
  bool tty() const { return tty_; }
  // Whether to redraw now: when forced, or `interval` after the last redraw.
  bool due(std::chrono::milliseconds interval, bool force);
  void draw(const std::string& text);
  void clear();  // erases the line, so that a message can take its place
  void end();    // ends the line, so that messages go below it
  bool open() const { return open_; }

 private:
  bool tty_, open_ = false;
  std::chrono::steady_clock::time_point last_draw_;
};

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

  bool enabled_;
  StatusLine line_;
  bool approach_said_ = false;
  double nu_start_, nu_end_;
  long long first_step_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace granular::app
