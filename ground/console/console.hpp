// The console's state, independent of how it is shown: latest telemetry with its arrival time,
// event log, limits, command verification, recording and latency statistics.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "console/commands.hpp"
#include "console/limits.hpp"
#include "console/recorder.hpp"
#include "link/ground_link.hpp"

namespace ground {

std::int64_t now_ns();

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
    double command_timeout_s = 5.0; // no final stage by then: TIMED_OUT
    std::string origin = "ground-console";
  };

  explicit Console(const Options& o);
  GroundLink& link() { return link_; }
  LimitsMonitor& limits() { return limits_; }
  Recorder& recorder() { return recorder_; }

  // Takes what arrived, updates everything, checks command timeouts.
  void pump();
  // Executes one command line (telecommand or console command). Returns a message for the log.
  std::string execute(const std::string& line, bool* quit);

  const std::optional<Telemetry>& latest() const { return latest_; }
  std::int64_t latest_recv_ns() const { return latest_recv_ns_; }
  bool stale(std::int64_t now) const;
  const std::deque<LogLine>& log() const { return log_; }
  const VerificationTracker& verification() const { return verification_; }
  std::uint64_t telemetry_count() const { return tlm_count_; }
  std::uint64_t telemetry_gaps() const { return tlm_gaps_; }
  std::uint64_t event_count() const { return evt_count_; }
  std::int64_t first_recv_ns() const { return first_recv_ns_; }
  const std::vector<std::int64_t>& latencies_ns() const { return latencies_; }
  const std::vector<std::string>& event_texts() const { return event_texts_; }
  // Sink for log lines as they happen (headless mode prints them).
  std::function<void(const LogLine&)> on_log;

 private:
  void add_log(int severity, const std::string& text);
  void record(bool written);
  void on_telemetry(const Telemetry& t);
  void on_event(const Event& e);
  void on_ack(const CommandAck& a);

  Options opt_;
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
  std::uint64_t next_cmd_ = 1;
  std::deque<LogLine> log_;
  std::vector<std::int64_t> latencies_;
  std::vector<std::string> event_texts_;
};

double percentile(std::vector<std::int64_t> v, double p);

}  // namespace ground
