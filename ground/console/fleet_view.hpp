// The console's fleet view: one row per follower spacecraft seen on the telemetry topic (at most
// kMaxFollowers; samples of further ids are counted and dropped), each with its own stream
// state (the sequence checks below), latest sample, limits (its set from the limits file),
// latency statistics and health: LIVE, STALE (no sample for stale_s) or LOST (none for lost_s).
//
// With an expected fleet (expect(), the console's --fleet) only the listed ids get a row: a
// sample of another id is not taken (the console counts it), and a listed id not yet heard is
// listed by not_heard(). Without one, any id's first sample opens a row.
//
// Sequence checks, per row (until the link is authenticated anyone on the domain can write a
// sample): a sample continues the row's stream if its seq is 1..kSeqWindow ahead of the last one
// (the difference minus one is counted as lost); anything else is rejected and counted by
// reason. A new stream (a restarted source, an outage longer than the window) is followed only
// after kResyncSamples rejected samples in a row, each within the window of the one before, once
// the row has been silent for stale_s. A LOST row (silent for lost_s once its run was under way)
// takes no sample at once, not even the next seq: its samples are held ("unconfirmed") until
// kResyncSamples of them in a row are consistent, and then it rejoins, so a single forged sample
// cannot revive it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "console/latency_stats.hpp"
#include "console/limits.hpp"
#include "link/ground_link.hpp"

namespace ground {

// Why a telemetry sample was not taken as real (counted per follower).
enum class TelemetryRejection : std::uint8_t {
  kNone = 0,
  kJumpAhead,    // more than kSeqWindow ahead of the last sample
  kBackwards,    // behind the last sample
  kDuplicate,    // the last sample's seq again
  kUnconfirmed,  // a LOST follower's sample, held until kResyncSamples in a row agree
  kCount
};
const char* to_string(TelemetryRejection r);

enum class FleetHealth : std::uint8_t { kLive, kStale, kLost };
const char* to_string(FleetHealth h);

struct FleetRow {
  std::uint32_t id = 0;
  Telemetry latest{};
  std::int64_t recv_ns = 0;        // arrival of the latest sample taken
  std::int64_t first_recv_ns = 0;  // of the first one
  std::uint64_t samples = 0;       // taken
  std::uint64_t gaps = 0;          // seqs missing within the stream ("lost samples")
  std::array<std::uint64_t, static_cast<std::size_t>(TelemetryRejection::kCount)> rejected{};
  std::uint64_t resyncs = 0;       // new streams followed (a restart, LOST or not)
  std::uint64_t times_lost = 0;    // silences that made it LOST (its run under way)
  std::uint64_t rejoins = 0;       // returns from LOST
  std::int64_t stale_ns = 0;       // time spent STALE (silent beyond stale_s, not yet LOST)
  std::int64_t lost_ns = 0;        // time spent LOST (silent beyond lost_s)
  std::uint64_t candidate_seq = 0; // the last rejected sample, and how many in a row led to it
  std::uint64_t candidate_run = 0;
  LimitsMonitor limits;
  std::uint64_t limit_violations = 0;  // latched transitions to a worse state
  LatencyStats latency;
  bool lost_reported = false;
  std::uint64_t rejected_total() const;
};

// What became of one sample.
struct FleetTake {
  FleetRow* row = nullptr;  // null: a new spacecraft and no room for it, or not in the expected fleet
  TelemetryRejection rejected = TelemetryRejection::kNone;
  bool taken = false;
  bool first = false;       // the row's first sample
  bool resync = false;      // taken as the start of a new stream
  bool rejoined = false;    // the row was LOST and is live again
  std::uint64_t prev_seq = 0;
  std::uint64_t lost_samples = 0;  // counted into gaps by this sample
  std::int64_t silence_ns = 0;     // since the previous sample taken
  std::vector<LimitTransition> transitions;
};

class FleetView {
 public:
  static constexpr std::size_t kMaxSpacecraft = kMaxFollowers;
  static constexpr std::uint64_t kSeqWindow = 10000;
  static constexpr std::uint64_t kResyncSamples = 10;
  FleetView(double stale_s, double lost_s) : stale_ns_(stale_s * 1e9), lost_ns_(lost_s * 1e9) {}

  // Applies the sequence checks; a taken sample updates the row (limits, latency, counts).
  FleetTake on_telemetry(const Telemetry& t, std::int64_t now, const LimitsConfig& limits);
  // Every row takes its set from `limits` again (latches cleared).
  void configure(const LimitsConfig& limits);
  // The ids the fleet is to have (sorted, at most kMaxSpacecraft; empty: any id).
  void expect(const std::vector<std::uint32_t>& ids) { expected_ = ids; }
  const std::vector<std::uint32_t>& expected() const { return expected_; }
  bool listed(std::uint32_t id) const;
  // Listed ids that have no row yet (never heard).
  std::vector<std::uint32_t> not_heard() const;
  // "sc K  NOT HEARD", for the dashboard.
  static std::string not_heard_text(std::uint32_t id);
  FleetHealth health(const FleetRow& r, std::int64_t now) const;
  // Rows that have just gone LOST (each reported once until it is heard again).
  std::vector<std::uint32_t> newly_lost(std::int64_t now);
  // Time spent STALE and LOST, the current silence included.
  void silence(const FleetRow& r, std::int64_t now, std::int64_t* stale_ns, std::int64_t* lost_ns) const;
  const std::vector<FleetRow>& rows() const { return rows_; }  // sorted by id
  const FleetRow* row(std::uint32_t id) const;
  FleetRow* row(std::uint32_t id);
  std::uint64_t dropped() const { return dropped_; }
  // "id mode e1 e2 e3 |F| limits health age lost rejoined" per row, for the dashboard.
  std::string row_text(const FleetRow& r, std::int64_t now) const;

 private:
  TelemetryRejection check_sequence(FleetRow* r, const Telemetry& t, std::int64_t now, bool lost, bool* resync) const;
  // Adds a silence of silence_ns to the time spent STALE and LOST.
  void add_silence(std::int64_t silence_ns, std::int64_t* stale_ns, std::int64_t* lost_ns) const;
  double stale_ns_, lost_ns_;
  std::vector<FleetRow> rows_;
  std::vector<std::uint32_t> expected_;
  std::uint64_t dropped_ = 0;
};

}  // namespace ground
