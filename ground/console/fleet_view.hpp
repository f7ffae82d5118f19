// The console's fleet view: one row per follower spacecraft seen on the telemetry topic (at most
// kMaxSpacecraft; samples of further ids are counted and dropped), each with its latest sample,
// its own limits (a copy of the console's definitions) and its health: LIVE, STALE (no sample
// for stale_s) or LOST (none for lost_s). A sample is taken only if its seq follows the row's
// last one within Console::kSeqWindow (a repeated, old or far-ahead seq is counted as rejected).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "console/limits.hpp"
#include "link/ground_link.hpp"

namespace ground {

enum class FleetHealth : std::uint8_t { kLive, kStale, kLost };
const char* to_string(FleetHealth h);

struct FleetRow {
  std::uint32_t id = 0;
  Telemetry latest{};
  std::int64_t recv_ns = 0;
  std::uint64_t samples = 0, rejected = 0;
  LimitsMonitor limits;
  bool lost_reported = false;
};

class FleetView {
 public:
  static constexpr std::size_t kMaxSpacecraft = 32;
  FleetView(double stale_s, double lost_s) : stale_ns_(stale_s * 1e9), lost_ns_(lost_s * 1e9) {}

  // False if the sample was rejected (sequence) or its spacecraft did not fit.
  bool on_telemetry(const Telemetry& t, std::int64_t now, const LimitsMonitor& limits_template);
  FleetHealth health(const FleetRow& r, std::int64_t now) const;
  // Rows that have just gone LOST (each reported once until it is heard again).
  std::vector<std::uint32_t> newly_lost(std::int64_t now);
  const std::vector<FleetRow>& rows() const { return rows_; }  // sorted by id
  const FleetRow* row(std::uint32_t id) const;
  std::uint64_t dropped() const { return dropped_; }
  // "id mode e1 e2 e3 |F| limits health age" per row, for the log and the headless summary.
  std::string row_text(const FleetRow& r, std::int64_t now) const;

 private:
  double stale_ns_, lost_ns_;
  std::vector<FleetRow> rows_;
  std::uint64_t dropped_ = 0;
};

}  // namespace ground
