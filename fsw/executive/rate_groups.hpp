// Fixed-step rate-group scheduler (F' style). A base tick drives every group; group i runs on
// ticks where tick % divider == offset. Each run is timed against the group's budget; a run over
// budget is an overrun. A tick is a slip if its groups together exceed the base period, or if it
// starts late by the clock: more than one base period after its due time (the previous tick's
// start + one base period), e.g. after the process was stopped or starved. At most one slip per
// tick.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace fsw::executive {

std::int64_t monotonic_ns();

struct RateGroupStats {
  std::uint64_t runs = 0;
  std::uint64_t overruns = 0;
  std::int64_t last_ns = 0;
  std::int64_t max_ns = 0;
};

class RateGroupScheduler {
 public:
  static constexpr std::size_t kMaxGroups = 4;
  using Task = void (*)(void* context, std::uint64_t tick);

  struct Group {
    const char* name = "";
    std::uint32_t divider = 1;
    std::uint32_t offset = 0;
    std::int64_t budget_ns = 0;
    Task task = nullptr;
    void* context = nullptr;
  };

  using Clock = std::int64_t (*)();  // monotonic ns (injectable for tests)
  explicit RateGroupScheduler(std::int64_t base_period_ns, Clock clock = &monotonic_ns)
      : base_period_ns_(base_period_ns), clock_(clock) {}
  // Initialisation only. Returns false if the table is full or the group is malformed.
  bool add(const Group& g);
  // Runs the groups due at this tick (in table order) and times them.
  void run_tick(std::uint64_t tick);

  std::size_t size() const { return n_; }
  const Group& group(std::size_t i) const { return groups_[i]; }
  const RateGroupStats& stats(std::size_t i) const { return stats_[i]; }
  std::uint64_t slips() const { return slips_; }
  std::uint64_t late_ticks() const { return late_ticks_; }  // slips by a late start
  std::uint64_t total_overruns() const;

 private:
  std::int64_t base_period_ns_;
  Clock clock_;
  std::int64_t last_start_ns_ = 0;
  bool started_ = false;
  std::array<Group, kMaxGroups> groups_{};
  std::array<RateGroupStats, kMaxGroups> stats_{};
  std::size_t n_ = 0;
  std::uint64_t slips_ = 0;
  std::uint64_t late_ticks_ = 0;
};

}  // namespace fsw::executive
