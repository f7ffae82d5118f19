// The console's state, independent of how it is shown: latest telemetry with its arrival time,
// event log, limits, command verification, recording and latency statistics.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include "console/commands.hpp"
#include "console/fleet_view.hpp"
#include "console/limits.hpp"
#include "console/recorder.hpp"
#include "console/signer.hpp"
#include "link/ground_link.hpp"

namespace ground {

std::int64_t now_ns();

// What came from a spacecraft id outside Options::fleet (refused, counted, never a row).
enum class NotInFleet : std::uint8_t { kTelemetry = 0, kEvent, kAck, kCount };
const char* to_string(NotInFleet k);

struct LogLine {
  std::int64_t recv_ns = 0;
  int severity = 1;   // 0 debug .. 4 critical (events); limits and acks map onto it
  std::string text;
};

class Console {
 public:
  struct Options {
    std::uint32_t spacecraft_id = 1;
    double stale_s = 1.0;           // a point older than this is marked stale
    double lost_s = 3.0;            // a follower silent this long is LOST in the fleet view
    double command_timeout_s = 5.0; // no final stage by then: TIMED_OUT
    std::string origin = "ground-console";
    // Without a command key (signer().open()) telecommands are refused on the ground unless
    // insecure: then they go out unauthenticated (only an fsw started --insecure takes them).
    bool insecure = false;
    // The spacecraft ids expected (--fleet, parse_fleet_ids: sorted, at most kMaxFollowers).
    // Empty: any id's first sample opens a row (a forger could fill the rows with ids nobody
    // flies); the link then reads spacecraft_id's partition only (link_fleet()), so only that id
    // arrives.
    std::vector<std::uint32_t> fleet;
  };
  // Event texts kept for the summary (the newest; the count of older ones is events_dropped()).
  static constexpr std::size_t kKeepEvents = 1000;
  // The sequence checks, per follower (FleetView): a sample up to kSeqWindow seqs ahead of the
  // last one continues the stream; a new stream is followed after kResyncSamples in a row once
  // the stream shown has been silent for Options::stale_s; a LOST follower rejoins likewise.
  static constexpr std::uint64_t kSeqWindow = FleetView::kSeqWindow;
  static constexpr std::uint64_t kResyncSamples = FleetView::kResyncSamples;

  explicit Console(const Options& o);
  // The spacecraft whose partitions the link reads: --fleet, or without it the one followed
  // (--spacecraft). A sample read in K's partition claiming another id never gets here.
  std::vector<std::uint32_t> link_fleet() const;
  GroundLink& link() { return link_; }
  const GroundLink& link() const { return link_; }
  // The limits file's sets; set_limits() gives every follower its own (latches cleared).
  const LimitsConfig& limits_config() const { return limits_config_; }
  void set_limits(const LimitsConfig& c);
  // The selected follower's limits (its set, and its latches once it has been heard).
  const LimitsMonitor& limits() const;
  Recorder& recorder() { return recorder_; }
  const Recorder& recorder() const { return recorder_; }

  // Takes what arrived, updates everything, checks command timeouts.
  void pump();
  // Executes one command line (telecommand or console command) at time `now` (the clock of
  // on_telemetry's arrivals; now_ns() without it). Returns a message for the log.
  std::string execute(const std::string& line, bool* quit) { return execute(line, quit, now_ns()); }
  std::string execute(const std::string& line, bool* quit, std::int64_t now);
  CommandSigner& signer() { return signer_; }

  // Every follower seen (one row each); the detail view is the selected one (Options::spacecraft_id,
  // changed with "select K").
  const FleetView& fleet() const { return fleet_; }
  std::uint32_t selected() const { return opt_.spacecraft_id; }
  const Options& options() const { return opt_; }
  // The selected follower's stream (null / zero before it has been heard).
  const Telemetry* latest() const;
  std::int64_t latest_recv_ns() const;
  bool stale(std::int64_t now) const;
  std::uint64_t telemetry_count() const;
  std::uint64_t telemetry_gaps() const;
  std::int64_t first_recv_ns() const;
  const LatencyStats& latency() const;
  std::uint64_t telemetry_rejected(TelemetryRejection r) const;
  std::uint64_t telemetry_rejected_total() const;
  std::uint64_t telemetry_resyncs() const;
  // The first sample of any follower (0: none yet): scripted commands count from it.
  std::int64_t fleet_first_recv_ns() const { return fleet_first_recv_ns_; }

  // Samples, events and acks refused because their id is not in Options::fleet.
  std::uint64_t not_in_fleet(NotInFleet k) const { return not_in_fleet_[static_cast<std::size_t>(k)]; }
  std::uint64_t not_in_fleet_total() const;

  const std::deque<LogLine>& log() const { return log_; }
  const VerificationTracker& verification() const { return verification_; }
  // Events of every follower, and the console's own fleet events (LOST, rejoined).
  std::uint64_t event_count() const { return evt_count_; }
  const std::deque<std::string>& event_texts() const { return event_texts_; }
  std::uint64_t events_dropped() const { return evt_count_ - event_texts_.size(); }
  // Sink for log lines as they happen (headless mode prints them).
  std::function<void(const LogLine&)> on_log;

  // What pump() does with each sample the link delivers, arrival time now (public for tests).
  void on_telemetry(const Telemetry& t, std::int64_t now);
  void on_event(const Event& e, std::int64_t now);
  void on_ack(const CommandAck& a, std::int64_t now);
  // What pump() does after taking samples: LOST followers and command time-outs.
  void check_fleet(std::int64_t now);

 private:
  const FleetRow* selected_row() const;  // null before the selected follower is heard
  void add_log(int severity, const std::string& text);
  void record(bool written);
  // Logs a rejection: the first ten of a kind, then every thousandth (the counts are exact).
  void log_rejection(std::uint64_t count, const std::string& text);
  // "" for the selected follower, "sc K: " for another (log lines, event texts).
  std::string who(std::uint32_t spacecraft_id) const;
  // An event the console itself raises about a follower: kept, logged and recorded as its events are.
  void fleet_event(std::uint32_t spacecraft_id, int severity, double t, const std::string& text, std::int64_t now);
  // False (counted and logged) for an id outside Options::fleet.
  bool in_fleet(NotInFleet kind, std::uint32_t spacecraft_id);
  void log_take(const Telemetry& t, const FleetTake& k, std::int64_t now);
  // A log line for each reopen of the link after a CRL change (and each failed one).
  void log_crl_reloads();
  // A log line for samples the link refused as claiming another spacecraft than their partition's.
  void log_partition_mismatches();

  // "@all CMD" (every spacecraft: the broadcast id), "@K CMD" (spacecraft K), "select K";
  // false after the error line. `line` is left with the command itself.
  bool take_address(std::string* line, std::uint32_t* target, bool* handled, std::string* message);
  std::string acknowledge_limit(std::uint32_t target, const std::string& point);

  Options opt_;
  FleetView fleet_;
  GroundLink link_;
  LimitsConfig limits_config_;
  LimitsMonitor unseen_limits_;  // the selected follower's set before it is heard
  Recorder recorder_;
  bool record_error_reported_ = false;
  VerificationTracker verification_;
  std::int64_t fleet_first_recv_ns_ = 0;
  std::uint64_t evt_count_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(NotInFleet::kCount)> not_in_fleet_{};
  std::uint64_t next_cmd_ = 1;
  std::uint64_t crl_reloads_logged_ = 0;
  std::uint64_t crl_failures_logged_ = 0;
  std::uint64_t mismatches_logged_ = 0;
  bool crl_down_logged_ = false;  // the link is down after a failed reopen, and it was said
  CommandSigner signer_;
  std::deque<LogLine> log_;
  std::deque<std::string> event_texts_;
};

double percentile(std::vector<std::int64_t> v, double p);

}  // namespace ground
