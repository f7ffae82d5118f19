#include "app/fleet_safety.hpp"

#include <limits>

namespace fsw::sim {

FleetSafety::FleetSafety(int followers, double keep_out_m, std::FILE* log)
    : n_(followers),
      keep_out_(keep_out_m),
      log_(log),
      last_min_(std::numeric_limits<double>::infinity()),
      inside_(static_cast<std::size_t>(followers * followers), 0) {
  events_.reserve(kMaxStoredEvents);
}

void FleetSafety::record(double t, const std::vector<gnc::Vec3>& x) {
  last_min_ = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      const double d = (x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)]).norm();
      if (d < last_min_) last_min_ = d;
      if (!any_ || d < min_) {
        any_ = true;
        min_ = d;
        min_t_ = t;
        min_a_ = i + 1;
        min_b_ = j + 1;
      }
      std::uint8_t& in = inside_[static_cast<std::size_t>(i * n_ + j)];
      const bool now = d < keep_out_;
      if (now && in == 0) {
        ++event_count_;
        if (events_.size() < kMaxStoredEvents) events_.push_back({t, i + 1, j + 1, d});
        if (log_ != nullptr) {
          std::fprintf(log_, "sim: keep-out: followers %d and %d at %.3f m < %.3f m, t=%.1f s\n", i + 1, j + 1, d,
                       keep_out_, t);
        }
      }
      in = now ? 1 : 0;
    }
  }
}

nlohmann::json FleetSafety::json() const {
  nlohmann::json j;
  j["keep_out_m"] = keep_out_;
  if (any_) {
    j["min_distance_m"] = min_;
    j["min_distance_t_s"] = min_t_;
    j["min_distance_pair"] = {min_a_, min_b_};
  } else {
    j["min_distance_m"] = nullptr;  // one follower: no pair
  }
  nlohmann::json ev = nlohmann::json::array();
  for (const auto& e : events_) ev.push_back({{"t_s", e.t}, {"pair", {e.a, e.b}}, {"distance_m", e.distance}});
  j["keep_out_events"] = ev;
  j["keep_out_event_count"] = event_count_;
  return j;
}

}  // namespace fsw::sim
