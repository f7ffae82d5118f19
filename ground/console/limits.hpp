// Limits monitoring in the manner of COSMOS's Limits Monitor: each monitored point has
// red/yellow low/high thresholds (any may be absent); the worst state seen is latched until the
// operator acknowledges it, and then falls back to the current state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "link/ground_link.hpp"

namespace ground {

enum class LimitState { kGreen = 0, kYellowLow, kYellowHigh, kRedLow, kRedHigh };
const char* to_string(LimitState s);
int severity(LimitState s);  // 0 green, 1 yellow, 2 red

struct LimitDef {
  std::string point;
  int index = -1;  // into telemetry_points()
  std::optional<double> red_low, yellow_low, yellow_high, red_high;
  LimitState classify(double v) const;
};

struct LimitStatus {
  LimitState current = LimitState::kGreen;
  LimitState latched = LimitState::kGreen;
  double value = 0.0;
  double worst_value = 0.0;
};

struct LimitTransition {
  std::string point;
  LimitState from_latched;
  LimitState to_latched;
  double value;
};

// A limits file (TOML): the default set, one [limits.<point>] table per point with any of
// red_low, yellow_low, yellow_high, red_high, applied to every follower; and per-follower
// sections [follower.<K>.limits.<point>] (K a spacecraft id, parse_spacecraft_id; at most
// kMaxFollowers sections): a point named there replaces the default's definition of that point for follower K
// (or adds it); the points it does not name keep the default's.
// The largest limits file read: one table per telemetry point for the default set and for
// each of the fleet's followers is a few kilobytes.
inline constexpr std::size_t kMaxLimitsFileBytes = 1 << 20;

class LimitsConfig {
 public:
  // Each returns false with a message on any error (and then leaves the configuration as it was).
  bool load_file(const std::string& path, std::string* error);
  bool load_string(const std::string& toml_text, std::string* error);
  const std::vector<LimitDef>& defaults() const { return defaults_; }
  // The set that applies to follower `id`: the defaults, with its section's points in their place.
  std::vector<LimitDef> defs_for(std::uint32_t id) const;
  // The followers that have a section of their own, with their points (as written), by id.
  const std::vector<std::pair<std::uint32_t, std::vector<LimitDef>>>& overrides() const { return overrides_; }

 private:
  // Parses with `parse` (the file or the string; `origin` names it in messages) and, if the
  // document is valid, replaces the configuration with it (limits.cpp).
  template <class Parse>
  bool load(const Parse& parse, const std::string& origin, std::string* error);
  std::vector<LimitDef> defaults_;
  std::vector<std::pair<std::uint32_t, std::vector<LimitDef>>> overrides_;
};

class LimitsMonitor {
 public:
  LimitsMonitor() = default;
  explicit LimitsMonitor(const std::vector<LimitDef>& defs) {
    for (const auto& d : defs) add(d);
  }
  void add(const LimitDef& def);

  // Updates every monitored point; returns the changes of the latched states.
  std::vector<LimitTransition> update(const Telemetry& t);
  // Acknowledges one point ("all" for every point): the latch falls back to the current state.
  bool acknowledge(const std::string& point);

  const std::vector<LimitDef>& defs() const { return defs_; }
  const std::vector<LimitStatus>& status() const { return status_; }
  const LimitStatus* status_of(const std::string& point) const;
  int latched_count() const;

 private:
  std::vector<LimitDef> defs_;
  std::vector<LimitStatus> status_;
};

}  // namespace ground
