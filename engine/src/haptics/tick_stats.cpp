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

}  // namespace hapto::engine
