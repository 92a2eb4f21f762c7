// The GUI's frame-time histogram against the sorted list it replaced: the same
// median (t[n/2] of the sorted times) to within half a bin, the same count and
// total, for a long run of frame times spread over three decades.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "gui/frame_times.hpp"

namespace {

using granular::gui::FrameTimes;

TEST(FrameTimes, MedianMatchesTheSortedTimesToHalfABin) {
  for (const std::size_t n : {1u, 2u, 7u, 1000u, 200001u}) {
    SCOPED_TRACE(n);
    std::mt19937_64 rng(n);
    std::lognormal_distribution<double> times(std::log(0.016), 1.0);  // around 60 fps
    FrameTimes h;
    std::vector<double> t;
    double total = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = times(rng);
      h.add(s), t.push_back(s), total += s;
    }
    std::sort(t.begin(), t.end());
    EXPECT_EQ(h.count(), n);
    EXPECT_NEAR(h.total_seconds(), total, 1e-12 * total);
    EXPECT_NEAR(h.median() / t[n / 2], 1.0, 0.5 * FrameTimes::kWidth * 1.01);
  }
}

TEST(FrameTimes, GlitchesAreNotFramesAndExtremesLandInTheEndBins) {
  FrameTimes h;
  EXPECT_EQ(h.median(), 0.0);
  h.add(NAN), h.add(-1.0);
  EXPECT_EQ(h.count(), 0u);
  h.add(0.0), h.add(0.0), h.add(1e3);
  EXPECT_EQ(h.count(), 3u);
  EXPECT_LT(h.median(), FrameTimes::kMin * 1.01);  // the middle of {0, 0, 1000}
  h.add(1e3), h.add(1e3);
  EXPECT_GT(h.median(), FrameTimes::kMax * 0.99);
}

}  // namespace
