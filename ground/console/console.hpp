// The console's state, independent of how it is shown: latest telemetry with its arrival time,
// event log, limits, command verification, recording and latency statistics.
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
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

struct LogLine {
  std::int64_t recv_ns = 0;
  int severity = 1;   // 0 debug .. 4 critical (events); limits and acks map onto it
  std::string text;
};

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

// Why a telemetry sample was not taken as real. Until the link is authenticated anyone on the
// domain can write a sample; one whose seq is not plausibly the next of the stream shown is
// counted and dropped instead of being shown, latching limits or counting "lost" samples.
enum class TelemetryRejection : std::uint8_t {
  kNone = 0,
  kJumpAhead,  // more than Console::kSeqWindow ahead of the last sample
  kBackwards,  // behind the last sample
  kDuplicate,  // the last sample's seq again
  kCount
};
const char* to_string(TelemetryRejection r);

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
  };
  // Event texts kept for the summary (the newest; the count of older ones is events_dropped()).
  static constexpr std::size_t kKeepEvents = 1000;
  // A sample up to this many seqs ahead of the last one continues the stream (the difference
  // minus one is counted as lost); anything else is rejected.
  static constexpr std::uint64_t kSeqWindow = 10000;
  // Rejected samples become the new stream (a restarted source, an outage longer than the
  // window) only when this many arrive in a row, each within the window of the one before, and
  // the stream shown has been silent for Options::stale_s: a forger cannot take over a live
  // stream, and a single sample never moves the reference.
  static constexpr std::uint64_t kResyncSamples = 10;

  explicit Console(const Options& o);
  GroundLink& link() { return link_; }
  LimitsMonitor& limits() { return limits_; }
  Recorder& recorder() { return recorder_; }

  // Takes what arrived, updates everything, checks command timeouts.
  void pump();
  // Executes one command line (telecommand or console command). Returns a message for the log.
  std::string execute(const std::string& line, bool* quit);
  CommandSigner& signer() { return signer_; }

  const std::optional<Telemetry>& latest() const { return latest_; }
  // Every follower seen (one row each); the detail view is the selected one (Options::spacecraft_id,
  // changed with "select K").
  const FleetView& fleet() const { return fleet_; }
  std::uint32_t selected() const { return opt_.spacecraft_id; }
  std::int64_t latest_recv_ns() const { return latest_recv_ns_; }
  bool stale(std::int64_t now) const;
  const std::deque<LogLine>& log() const { return log_; }
  const VerificationTracker& verification() const { return verification_; }
  std::uint64_t telemetry_count() const { return tlm_count_; }
  std::uint64_t telemetry_gaps() const { return tlm_gaps_; }
  std::uint64_t event_count() const { return evt_count_; }
  std::int64_t first_recv_ns() const { return first_recv_ns_; }
  const LatencyStats& latency() const { return latency_; }
  const std::deque<std::string>& event_texts() const { return event_texts_; }
  std::uint64_t events_dropped() const { return evt_count_ - event_texts_.size(); }
  std::uint64_t telemetry_rejected(TelemetryRejection r) const { return tlm_rejected_[static_cast<std::size_t>(r)]; }
  std::uint64_t telemetry_rejected_total() const;
  std::uint64_t telemetry_resyncs() const { return tlm_resyncs_; }
  // Sink for log lines as they happen (headless mode prints them).
  std::function<void(const LogLine&)> on_log;

  // What pump() does with each sample the link delivers, arrival time now (public for tests).
  void on_telemetry(const Telemetry& t, std::int64_t now);
  void on_event(const Event& e, std::int64_t now);
  void on_ack(const CommandAck& a, std::int64_t now);

 private:
  void add_log(int severity, const std::string& text);
  void record(bool written);
  // Logs a rejection: the first ten of a kind, then every thousandth (the counts are exact).
  void log_rejection(std::uint64_t count, const std::string& text);
  TelemetryRejection check_sequence(const Telemetry& t, std::int64_t now, bool* resync);

  // "@all CMD" (every spacecraft: the broadcast id), "@K CMD" (spacecraft K), "select K";
  // false after the error line. `line` is left with the command itself.
  bool take_address(std::string* line, std::uint32_t* target, bool* handled, std::string* message);

  Options opt_;
  FleetView fleet_;
  GroundLink link_;
  LimitsMonitor limits_;
  Recorder recorder_;
  bool record_error_reported_ = false;
  VerificationTracker verification_;
  std::optional<Telemetry> latest_;
  std::int64_t latest_recv_ns_ = 0;
  std::int64_t first_recv_ns_ = 0;
  std::uint64_t tlm_count_ = 0;
  std::uint64_t tlm_gaps_ = 0;
  std::uint64_t evt_count_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(TelemetryRejection::kCount)> tlm_rejected_{};
  std::uint64_t tlm_resyncs_ = 0;
  std::uint64_t candidate_seq_ = 0;  // the last rejected sample, and how many in a row led to it
  std::uint64_t candidate_run_ = 0;
  std::uint64_t next_cmd_ = 1;
  CommandSigner signer_;
  std::deque<LogLine> log_;
  LatencyStats latency_;
  std::deque<std::string> event_texts_;
};

double percentile(std::vector<std::int64_t> v, double p);

}  // namespace ground
