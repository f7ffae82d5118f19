// Inter-follower safety over a run: the minimum distance between any two followers (when, which
// pair) and the keep-out events -- a pair coming closer than the scenario's keep-out radius
// ([fleet].keep_out_m), one event each time a pair enters it. O(N^2) pairs per step, N <= 32.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <vector>

#include "gnc/common/types.hpp"

namespace fsw::sim {

struct KeepOutEvent {
  double t = 0.0;
  int a = 0, b = 0;      // follower ids, a < b
  double distance = 0.0;  // m, at the step the pair entered the keep-out sphere
};

class FleetSafety {
 public:
  FleetSafety(int followers, double keep_out_m, std::FILE* log);
  // The followers' ECI positions at time t (index i is follower i + 1).
  void record(double t, const std::vector<gnc::Vec3>& positions);
  // Minimum distance over the pairs at the last record (infinity for one follower).
  double last_min() const { return last_min_; }
  nlohmann::json json() const;

  static constexpr std::size_t kMaxStoredEvents = 256;  // further events are counted only

 private:
  int n_;
  double keep_out_;
  std::FILE* log_;
  double min_ = 0.0, min_t_ = 0.0, last_min_ = 0.0;
  int min_a_ = 0, min_b_ = 0;
  bool any_ = false;
  std::vector<std::uint8_t> inside_;  // per pair (i < j): inside the keep-out sphere last step
  std::vector<KeepOutEvent> events_;
  std::uint64_t event_count_ = 0;
};

}  // namespace fsw::sim
