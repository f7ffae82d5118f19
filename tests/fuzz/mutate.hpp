// Helpers of the structure-aware mutators (LLVMFuzzerCustomMutator of each fuzz target): a small
// deterministic RNG seeded by libFuzzer, and the values that sit on or next to a check's edge.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

// libFuzzer's own byte-level mutator (provided by libFuzzer, or by fuzz_driver.cpp).
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);

namespace fuzz {

class Rng {
 public:
  explicit Rng(unsigned seed) : s_(0x9E3779B97F4A7C15ull ^ seed) {}
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::size_t below(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(next() % n); }
  bool chance(unsigned one_in) { return below(one_in) == 0; }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_;
};

// A value that breaks a numeric check: non-finite, extreme, signed zero, denormal.
inline double hostile_double(Rng& r) {
  constexpr double kValues[] = {
      std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
      std::numeric_limits<double>::infinity(),  -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::max(),       -std::numeric_limits<double>::max(),
      std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
      0.0, -0.0, 1.0, -1.0, 1e308, 1e-308, 9.2233720368547758e18, 1e16,
  };
  return kValues[r.below(sizeof kValues / sizeof kValues[0])];
}

// v moved to, or just across, a bound: lo/hi themselves, one ulp either side, or a relative step.
inline double near_bound(Rng& r, double bound) {
  switch (r.below(5)) {
    case 0: return bound;
    case 1: return std::nextafter(bound, std::numeric_limits<double>::infinity());
    case 2: return std::nextafter(bound, -std::numeric_limits<double>::infinity());
    case 3: return bound * (1.0 + 1e-9);
    default: return bound * (1.0 - 1e-9);
  }
}

inline std::int64_t hostile_int64(Rng& r) {
  constexpr std::int64_t kValues[] = {0, -1, 1, std::numeric_limits<std::int64_t>::max(),
                                      std::numeric_limits<std::int64_t>::min(), 1000000000, (1ll << 53) + 1};
  return kValues[r.below(sizeof kValues / sizeof kValues[0])];
}

}  // namespace fuzz
