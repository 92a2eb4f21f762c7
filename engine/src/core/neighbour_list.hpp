// Verlet neighbour list with a skin, built from a cell list: O(N) per build.
//
// Design note. A pair is listed when its centres are closer than R_i + R_j + skin.
// The list stays exact (every touching pair is in it) until some grain has moved
// more than skin / 2 since the build, which needs_rebuild() checks; walls move only
// through the protocol, which calls invalidate(). Only pairs with at least one free
// grain are listed: free grains come first in State, so "i < n_free, j > i" already
// excludes every wall-wall pair. Distances use the minimum image in x (and in y for
// a periodic box): no image particles are ever made.
//
// A build files the particles by cell with their positions beside them, so that
// the search reads each row of a grain's 3 x 3 cells as one run, and keeps the
// pairs in reach without a branch on the outcome (mispredictions were most of a
// build's time); the pairs, and their order, are a brute force's.
//
// Partners of each grain are sorted by index. That makes the force sums' order
// independent of when the list was built (pairs that do not touch add exactly
// 0.0), so a run resumed from a checkpoint, which rebuilds the list at another
// step, gives the same bits as an uninterrupted one.
#pragma once

#include <vector>

#include "granular/state.hpp"
#include "thread_pool.hpp"

namespace granular {

class NeighbourList {
 public:
  // With a pool of T > 1 threads and at least kParallelGrains free grains, the
  // pairs are found in T ranges of grains at once; the list is the same either way.
  void build(const State& s, const Box& box, double skin, ThreadPool* pool = nullptr);
  static constexpr int kParallelGrains = 16384;
  bool needs_rebuild(const State& s, const Box& box) const;
  // The same test from the largest squared displacement since the build, which
  // the integrator measures while it moves the grains (one pass instead of two).
  bool needs_rebuild(double max_displacement2) const { return !valid_ || max_displacement2 > 0.25 * skin_ * skin_; }
  // Free grains' positions at the last build.
  const Eigen::ArrayXd& reference_x() const { return x0_; }
  const Eigen::ArrayXd& reference_y() const { return y0_; }
  void invalidate() { valid_ = false; }
  bool valid() const { return valid_; }

  // CSR: partners of free grain i are partner[start[i] .. start[i+1]).
  const std::vector<int>& start() const { return start_; }
  const std::vector<int>& partner() const { return partner_; }
  std::size_t pair_count() const { return partner_.size(); }
  long long builds() const { return builds_; }
  double skin() const { return skin_; }

 private:
  std::vector<int> start_, partner_;
  struct Item {  // a particle as filed in its cell
    double x, y, radius;
    int index;
  };
  std::vector<int> cell_start_, cell_of_, fill_;
  std::vector<Item> items_;  // by cell: particles of cell c at [cell_start_[c], cell_start_[c + 1])
  std::vector<std::vector<int>> chunks_;  // a parallel build's per-thread lists
  Eigen::ArrayXd x0_, y0_;
  double skin_ = 0.0;
  bool valid_ = false;
  long long builds_ = 0;
};

// Minimum-image separation component for period L, given |d| < 1.5 L (positions
// are kept wrapped into [0, L)).
inline double minimum_image(double d, double L) {
  if (d > 0.5 * L) return d - L;
  if (d < -0.5 * L) return d + L;
  return d;
}

}  // namespace granular
