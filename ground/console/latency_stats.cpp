#include "console/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace ground {

std::size_t LatencyStats::bin(std::uint64_t v) {
  if (v < kSub) return static_cast<std::size_t>(v);
  const int k = 63 - __builtin_clzll(v);  // >= kSubBits
  const std::uint64_t sub = (v >> (k - kSubBits)) & (kSub - 1);
  return kSub + static_cast<std::size_t>(k - kSubBits) * kSub + static_cast<std::size_t>(sub);
}

double LatencyStats::bin_mid(std::size_t b) {
  if (b < kSub) return static_cast<double>(b);
  const int k = static_cast<int>((b - kSub) / kSub) + kSubBits;
  const double sub = static_cast<double>((b - kSub) % kSub);
  const double width = std::ldexp(1.0, k - kSubBits);
  return std::ldexp(1.0, k) + (sub + 0.5) * width;
}

void LatencyStats::add(std::int64_t v) {
  if (n_ == 0 || v < min_) min_ = v;
  if (n_ == 0 || v > max_) max_ = v;
  ++n_;
  ++bins_[bin(v < 0 ? 0u : static_cast<std::uint64_t>(v))];  // negative (clock skew): bin 0
}

double LatencyStats::percentile(double p) const {
  if (n_ == 0) return 0.0;
  if (p >= 100.0) return static_cast<double>(max_);
  const auto rank = static_cast<std::uint64_t>(p / 100.0 * static_cast<double>(n_ - 1) + 0.5);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen > rank) {
      return std::clamp(bin_mid(b), static_cast<double>(min_), static_cast<double>(max_));
    }
  }
  return static_cast<double>(max_);
}

}  // namespace ground
