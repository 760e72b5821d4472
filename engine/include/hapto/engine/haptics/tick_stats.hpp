// tick_stats.hpp: fixed-size histograms of tick period and compute time.
//
// 0.1 us bins up to 10 ms and one overflow bin: recording is a few instructions and
// never allocates; percentiles come from the counts.
#pragma once

#include <array>
#include <cstdint>

namespace hapto::engine {

class DurationHistogram {
 public:
  static constexpr int kBins = 100000;  // 0.1 us each: 0 .. 10 ms
  static constexpr double kBinS = 1e-7;

  void record(double seconds) noexcept {
    ++count_;
    if (seconds > max_) max_ = seconds;
    sum_ += seconds;
    long bin = static_cast<long>(seconds / kBinS);
    if (bin < 0) bin = 0;
    if (bin >= kBins) {
      ++overflow_;
      return;
    }
    ++bins_[static_cast<std::size_t>(bin)];
  }
  // the q-quantile (0 < q <= 1) in seconds; max() when it falls in the overflow
  double quantile(double q) const noexcept;
  double max() const noexcept { return max_; }
  double mean() const noexcept { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  std::uint64_t count() const noexcept { return count_; }
  void reset() noexcept;
  // other's durations added to these (one run's histogram over several engines)
  void add(const DurationHistogram& other) noexcept;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0, overflow_ = 0;
  double max_ = 0.0, sum_ = 0.0;
};

}  // namespace hapto::engine
