#include "executive/rate_groups.hpp"

#include <ctime>

namespace fsw::executive {

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

bool RateGroupScheduler::add(const Group& g) {
  if (n_ >= kMaxGroups || g.task == nullptr || g.divider == 0 || g.offset >= g.divider) {
    return false;
  }
  groups_[n_] = g;
  stats_[n_] = RateGroupStats{};
  ++n_;
  return true;
}

void RateGroupScheduler::run_tick(std::uint64_t tick) {
  const std::int64_t t0 = clock_();
  const bool late = started_ && base_period_ns_ > 0 && t0 - last_start_ns_ > 2 * base_period_ns_;
  started_ = true;
  last_start_ns_ = t0;
  if (late) {
    ++late_ticks_;
  }
  for (std::size_t i = 0; i < n_; ++i) {
    const Group& g = groups_[i];
    if (tick % g.divider != g.offset) {
      continue;
    }
    const std::int64_t s = clock_();
    g.task(g.context, tick);
    const std::int64_t dt = clock_() - s;
    RateGroupStats& st = stats_[i];
    ++st.runs;
    st.last_ns = dt;
    if (dt > st.max_ns) {
      st.max_ns = dt;
    }
    if (g.budget_ns > 0 && dt > g.budget_ns) {
      ++st.overruns;
    }
  }
  if (late || (base_period_ns_ > 0 && clock_() - t0 > base_period_ns_)) {
    ++slips_;
  }
}

std::uint64_t RateGroupScheduler::total_overruns() const {
  std::uint64_t n = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    n += stats_[i].overruns;
  }
  return n;
}

}  // namespace fsw::executive
