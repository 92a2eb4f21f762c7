// Which force kernel a World runs: the scalar one or the four-lane one of the
// vector paths (forces_four_lanes.cpp), found by timing them on the World's own
// state.
//
// Design note. The two give the same bits, so the choice is free to follow
// speed alone, and which is faster depends on the state and the processor: the
// scalar kernel's cost is its mispredicted branches, which a packing at rest
// (the same contacts step after step) makes predictable, and the four-lane
// one's is its shuffles and loads into lanes. On this project's AVX2 machine the
// four-lane kernel was faster on dense packings at rest and moving, and no
// slower where nothing touches (README, "Vector paths"); before its distance
// test had four lanes too, the scalar one was 1.2x faster at rest there. So at
// the end of every kPeriod passes both are timed again, in turn, and the faster
// one runs until the next trial. Until the first trial the four-lane one runs.
#pragma once

#include <algorithm>

namespace granular {

enum class ForceKernelKind { Scalar = 0, FourLane = 1 };

class ForceKernelChoice {
 public:
  static constexpr long long kPeriod = 500;
  static constexpr long long kTrials = 6;  // the period's last passes: scalar, four-lane, scalar, ...

  // One kernel from now on, no trials (benchmarks and tests); reset() undoes it.
  void force(ForceKernelKind kind) { forced_ = true, chosen_ = kind; }
  void reset() { *this = ForceKernelChoice(); }

  ForceKernelKind next() const {
    if (forced_) return chosen_;
    const long long phase = pass_ % kPeriod - (kPeriod - kTrials);  // after the first passes' cold caches
    if (phase >= 0) return phase % 2 == 0 ? ForceKernelKind::Scalar : ForceKernelKind::FourLane;
    return chosen_;
  }
  ForceKernelKind chosen() const { return chosen_; }
  // The pass that next() gave took this long. Each kernel's fastest trial pass
  // counts: a pass the machine interrupted says nothing about the kernel.
  void record(ForceKernelKind kind, double seconds) {
    if (forced_) return;
    const long long phase = pass_ % kPeriod - (kPeriod - kTrials);
    if (phase >= 0) {
      double& best = fastest_[static_cast<int>(kind)];
      best = phase < 2 ? seconds : std::min(best, seconds);
      if (phase == kTrials - 1)
        chosen_ = fastest_[1] <= fastest_[0] ? ForceKernelKind::FourLane : ForceKernelKind::Scalar;
    }
    ++pass_;
  }

 private:
  long long pass_ = 0;
  double fastest_[2] = {0.0, 0.0};
  ForceKernelKind chosen_ = ForceKernelKind::FourLane;
  bool forced_ = false;
};

}  // namespace granular
