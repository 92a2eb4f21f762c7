// Frame times for the "fps" script verb: a median over every frame of a long
// session in fixed memory. A vector of every frame time grew 8 bytes a frame
// (1 MB in a 30-minute soak); a histogram with bins 0.5 % wide gives the median
// to 0.25 % whatever the length of the run.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace granular::gui {

class FrameTimes {
 public:
  static constexpr double kMin = 1e-5;      // 10 us: faster frames land in the first bin
  static constexpr double kMax = 10.0;      // 10 s: slower frames land in the last bin
  static constexpr double kWidth = 0.005;   // each bin spans a factor e^0.005 (0.5 %)
  static constexpr int kBins = 2764;        // ceil(ln(kMax / kMin) / kWidth)

  void add(double seconds) {
    if (!(seconds >= 0)) return;  // NaN or negative: a clock glitch, not a frame
    ++bins_[static_cast<std::size_t>(bin(seconds))];
    ++count_;
    total_ += seconds;
  }
  std::uint64_t count() const { return count_; }
  double total_seconds() const { return total_; }
  // The middle frame time (the upper median for an even count, as t[n/2] of the
  // sorted times), as the geometric centre of its bin; 0 when empty.
  double median() const {
    if (count_ == 0) return 0.0;
    const std::uint64_t target = count_ / 2;
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[static_cast<std::size_t>(b)];
      if (seen > target) return kMin * std::exp((b + 0.5) * kWidth);
    }
    return kMax;
  }

 private:
  static int bin(double s) {
    if (s <= kMin) return 0;
    const int b = static_cast<int>(std::log(s / kMin) / kWidth);
    return b < kBins ? b : kBins - 1;
  }
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double total_ = 0;
};

}  // namespace granular::gui
