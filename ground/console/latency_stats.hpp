// Latency statistics in constant memory (one per follower): see LatencyStats.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace ground {

// Latency statistics in constant memory: exact count, min and max; p50/p99 from a log-linear
// histogram (32 bins per power of two: a quantile is within 1.6 % of the true sample value).
class LatencyStats {
 public:
  static constexpr int kSubBits = 5;
  static constexpr std::size_t kSub = std::size_t{1} << kSubBits;
  static constexpr std::size_t kBins = kSub + (63 - kSubBits) * kSub;

  void add(std::int64_t v);
  std::uint64_t count() const { return n_; }
  std::int64_t min() const { return n_ ? min_ : 0; }
  std::int64_t max() const { return n_ ? max_ : 0; }
  // The p-th percentile (0..100), with the rank rule of percentile() below; 100 is the max.
  double percentile(double p) const;

 private:
  static std::size_t bin(std::uint64_t v);
  static double bin_mid(std::size_t b);
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  std::int64_t min_ = 0;
  std::int64_t max_ = 0;
};

}  // namespace ground
