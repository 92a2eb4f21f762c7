// Progress of `granular ensemble` on stderr: a line per finished member, and on a
// terminal one bar for the whole ensemble under them, redrawn in place: members
// done of all, the ones running now, the time so far and an estimate of the time
// left (from the finished members' own times, per size). Not a terminal (a log
// file): the member lines only, as progress.hpp does for a sweep.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "granular/ensemble.hpp"
#include "progress.hpp"

namespace granular::app {

class EnsembleProgress {
 public:
  // enabled = false (--quiet) makes every call a no-op. `done` are the members
  // read back (their times seed the estimate); `todo` the ones to run on `jobs`.
  EnsembleProgress(bool enabled, std::size_t members, const std::vector<MemberResult>& done,
                   const std::vector<EnsembleMember>& todo, int jobs);
  void started(const EnsembleMember& m);
  void finished(const MemberResult& r);
  void stopped(const EnsembleMember& m);  // interrupted or failed: no longer running
  // Redraws the bar (a terminal only, at most four times a second); the main
  // thread calls it while the members run.
  void tick();
  void finish();  // ends the bar's line

  // "12 s", "3 min 12 s", "1 h 04 min".
  static std::string duration(double seconds);

 private:
  void draw_locked(bool force);
  double seconds_left_locked() const;  // NaN while a size has no finished member

  bool enabled_;
  StatusLine line_;
  std::size_t members_, done_ = 0;
  int jobs_;
  std::vector<EnsembleMember> todo_, running_;
  std::map<int, std::pair<double, int>> seconds_by_size_;  // total, count
  std::map<std::pair<std::uint64_t, int>, std::chrono::steady_clock::time_point> started_at_;
  std::chrono::steady_clock::time_point t0_;
  std::mutex mutex_;
};

}  // namespace granular::app
