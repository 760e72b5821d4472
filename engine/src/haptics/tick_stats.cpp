// tick_stats.cpp: quantiles from the histogram.
#include "hapto/engine/haptics/tick_stats.hpp"

#include <cmath>

namespace hapto::engine {

double DurationHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBins; ++b) {
    seen += bins_[static_cast<std::size_t>(b)];
    if (seen >= rank) return (b + 0.5) * kBinS;
  }
  return max_;
}

void DurationHistogram::reset() noexcept {
  bins_.fill(0);
  count_ = overflow_ = 0;
  max_ = sum_ = 0.0;
}

void DurationHistogram::add(const DurationHistogram& other) noexcept {
  for (std::size_t b = 0; b < bins_.size(); ++b) bins_[b] += other.bins_[b];
  count_ += other.count_;
  overflow_ += other.overflow_;
  if (other.max_ > max_) max_ = other.max_;
  sum_ += other.sum_;
}

}  // namespace hapto::engine
