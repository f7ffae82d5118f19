// The flight side of the ground link. The control thread talks only to four bounded lock-free
// SPSC queues (no heap, no locks, never blocks); a publisher thread owned by the bridge moves
// the items between the queues and Cyclone DDS:
//
//   control thread                      bridge thread                      DDS
//   push_telemetry() --> [telemetry] --> dds_write  ---------------------> formation/telemetry
//   push_event()     --> [events]    --> dds_write  ---------------------> formation/events
//   acknowledge()    --> [acks]      --> dds_write  ---------------------> formation/acks
//   poll_telecommand() <-- [commands] <-- decode, RECEIVED ack <---------- formation/commands
//
// Telemetry, events and acks are written in the partition "spacecraft-K" of this spacecraft's
// id (topics.hpp), the only one the fsw<K> DDS Security permissions publish in; the command
// reader is in the default partition (each command names its target inside its MAC).
//
// A full queue drops the item and counts it. The bridge thread itself rejects telecommands that
// cannot be decoded and, with an authenticator (the default; none only with --insecure), every
// one whose key, MAC or sequence number does not verify (fsw/security/command_auth.hpp): it
// verifies BEFORE enqueuing, so the command queue holds only verified commands and a flood of
// forged ones cannot crowd out an operator's. It also carries out RETIRE_KEY. Everything else is
// for the control thread to validate (validate_telecommand) and answer with acknowledge():
// ACCEPTED or REJECTED, then EXECUTED or FAILED. start()/stop() allocate and must be called
// outside the control loop.
//
// The command reader keeps every sample (KEEP_ALL, at most kCommandReaderHistory): a flood
// faster than the bridge thread takes is refused by Cyclone at that limit and delivered again
// later (reliable), so no command is overwritten unseen; each refusal is counted
// (commands_reader_full). With a CRL (BridgeConfig::crl_path) the bridge thread checks the
// file's mtime once a second (crl_watch.hpp); when it changes, it deletes and recreates the participant, so
// that every remote participant authenticates again against the new CRL (Cyclone's
// authentication plugin reads the CRL only when a participant is created).
//
// Acks are keyed by a lane, not by the command id (topics.hpp): every instance a Cyclone 0.10
// writer ever wrote stays in its key map, even unregistered, so keying by the command id let
// forged commands with fresh ids grow the fsw without bound. The bridge thread gives a command
// its lane when it has verified it (the RECEIVED ack follows the check): a verified command one
// of its own among the last kAckLanesVerified, a refused one one of kAckLanesRefused shared
// lanes (docs/ground.md "Bounded DDS resources").
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "interfaces/ground_port.hpp"
#include "io/dds/crl_watch.hpp"
#include "io/dds/match_watch.hpp"
#include "io/dds/spsc_queue.hpp"
#include "io/dds/telecommand.hpp"
#include "io/dds/topics.hpp"
#include "security/command_auth.hpp"

namespace fsw::io::dds {

using TelemetrySample = formation_ground_Telemetry;

using Severity = interfaces::Severity;

struct BridgeConfig {
  std::uint32_t spacecraft_id = 1;
  std::uint32_t domain_id = 0xFFFFFFFFu;  // DDS_DOMAIN_DEFAULT (CYCLONEDDS_URI decides)
  std::int64_t idle_wait_ns = 1000000;    // bridge thread: period of its queue polls
  // false (default): the bridge thread polls the queues every idle_wait_ns; the control thread
  // makes no system call at all (telemetry latency grows by up to idle_wait_ns).
  // true: every push also rings an eventfd so the bridge thread publishes at once. Measured on
  // a loaded 2-core host this cut latency p50 from ~750 to ~190 us but raised the control
  // cycle's p99 from ~10 us to ~2 ms (the woken thread preempts the control thread), so it is
  // only for hosts where the control thread runs SCHED_FIFO above the bridge thread.
  bool wake_on_push = false;
  // Verifies every telecommand (owned by the caller, used by the bridge thread only once
  // started). nullptr: the link is insecure (--insecure), reported in every telemetry sample.
  security::CommandAuthenticator* auth = nullptr;
  // The Cyclone configuration secures the link (link_security.hpp); reported in telemetry.
  bool transport_secured = false;
  // The CRL file of that configuration; empty: none to watch.
  std::string crl_path;
  std::int64_t crl_check_ns = kCrlCheckPeriodNs;  // how often the bridge thread looks at its mtime
  // The telemetry writer's first match with a reader (per participant) is announced on this
  // descriptor (match_watch.hpp; the fsw: stderr); -1: not announced.
  int match_announce_fd = -1;
};

struct BridgeCounters {
  std::uint64_t telemetry_dropped = 0;   // telemetry queue overflows (control thread side)
  std::uint64_t events_dropped = 0;
  std::uint64_t acks_dropped = 0;
  std::uint64_t commands_dropped = 0;    // command queue full (rejected with kQueueFull)
  std::uint64_t commands_malformed = 0;
  std::uint64_t commands_received = 0;
  std::uint64_t commands_unauthentic = 0;  // refused by the authenticator (any reason)
  std::uint64_t keys_retired = 0;          // RETIRE_KEY carried out
  std::uint64_t retire_refused = 0;        // RETIRE_KEY authentic but refused (unknown, last key)
  std::uint64_t telemetry_written = 0;
  std::uint64_t events_written = 0;
  std::uint64_t acks_written = 0;
  std::uint64_t write_errors = 0;
  std::uint64_t commands_reader_full = 0;  // samples Cyclone refused at the reader's limit (retried)
  std::uint64_t crl_reloads = 0;           // participant recreated after the CRL changed
  std::uint64_t crl_reload_failures = 0;   // recreation failed (retried each check)
  std::uint64_t ack_lanes_recycled = 0;    // a verified lane given to a newer command (its history gone)
  std::uint64_t ack_lane_misses = 0;       // a control-thread ack for a command no lane holds any more
  std::uint64_t telemetry_readers = 0;     // readers the telemetry writer matches now
  std::uint64_t telemetry_first_matches = 0;  // first matches announced (one per participant)
  std::int64_t drain_interval_max_ns = 0;  // longest time between two passes over the queues
};

class DdsBridge {
 public:
  // The telemetry queue holds what the control thread makes between two passes of the bridge
  // thread, so its depth is the highest sample rate times the longest interval between passes
  // to be ridden out. Rates: 10 Hz in flight (a sample every step at most); the lockstep SIL
  // runs as fast as the host allows, up to ~25 kHz measured here with a sample every step.
  // Interval: 1 ms when the thread gets the CPU, up to 25 ms measured (drain_interval_max) on
  // this 2-core host with two CPU-bound processes beside the SIL, the scheduler's slices. 64
  // covered 2.6 ms at 25 kHz and dropped 0.5-5 % there; 1024 covers 40 ms at 25 kHz (100 s in
  // flight), 400 kB. Longer starvation still drops, counted (telemetry_dropped).
  static constexpr std::size_t kTelemetryDepth = 1024;
  static constexpr std::size_t kEventDepth = 64;
  static constexpr std::size_t kCommandDepth = 16;
  static constexpr std::size_t kAckDepth = 64;

  explicit DdsBridge(const BridgeConfig& config)
      : config_(config), crl_(config.crl_path, config.crl_check_ns), tlm_match_(config.match_announce_fd, config.spacecraft_id) {}
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;
  ~DdsBridge();

  // Creates the participant, topics and endpoints and starts the bridge thread.
  bool start();
  // Drains what is queued (best effort), stops the thread and deletes the participant.
  void stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  // --- control thread: allocation-free, lock-free, never blocks -----------------------------
  // Queues one telemetry sample (spacecraft_id, seq, stamp_ns and telemetry_dropped are
  // filled in here). Returns false if the queue was full (counted).
  bool push_telemetry(const TelemetrySample& sample) noexcept;
  // Queues one event; text is truncated to 119 characters.
  bool push_event(Severity severity, double t, const char* text) noexcept;
  // Takes the next decoded telecommand, if any.
  bool poll_telecommand(Telecommand* out) noexcept;
  // Queues one verification stage for a command (ACCEPTED/REJECTED/EXECUTED/FAILED).
  bool acknowledge(const Telecommand& cmd, Stage stage, RejectReason reason) noexcept;

  // Any thread.
  BridgeCounters counters() const noexcept;
  bool insecure() const noexcept { return config_.auth == nullptr; }
  bool transport_secured() const noexcept { return config_.transport_secured; }

 private:
  struct EventItem {
    std::int64_t stamp_ns;
    double t;
    Severity severity;
    char text[120];
  };
  struct AckItem {
    std::uint64_t cmd_id;
    std::int64_t stamp_ns;
    CommandKind kind;
    Stage stage;
    RejectReason reason;
    std::uint32_t lane;  // set by the bridge thread
  };

  bool create_entities();
  void delete_entities();
  void watch_crl(std::int64_t now_ns);
  void write_event(const EventItem& e);
  void update_reader_status();
  void run();
  void ring() noexcept;
  bool drain();
  void write_telemetry(const TelemetrySample& s);
  void take_commands();
  void take_one(const formation_ground_Telecommand& sample);
  RejectReason verify(const Telecommand& c, const formation_ground_Telecommand& sample);
  void retire_key(const Telecommand& c, AckItem* a);
  void write_ack(const AckItem& a);
  std::uint32_t verified_lane(std::uint64_t cmd_id);
  std::uint32_t lane_of(std::uint64_t cmd_id);

  BridgeConfig config_;
  SpscQueue<TelemetrySample, kTelemetryDepth> telemetry_{};
  SpscQueue<EventItem, kEventDepth> events_{};
  SpscQueue<Telecommand, kCommandDepth> commands_{};
  SpscQueue<AckItem, kAckDepth> acks_{};
  std::uint64_t telemetry_seq_ = 0;   // control thread only
  std::uint64_t event_seq_ = 0;       // bridge thread only

  int doorbell_ = -1;  // eventfd: the control thread rings it after a push (write never blocks)
  std::int32_t participant_ = 0;
  std::int32_t tlm_writer_ = 0;
  std::int32_t evt_writer_ = 0;
  std::int32_t ack_writer_ = 0;
  std::int32_t cmd_reader_ = 0;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> commands_malformed_{0};
  std::atomic<std::uint64_t> commands_received_{0};
  std::atomic<std::uint64_t> keys_retired_{0};
  std::atomic<std::uint64_t> retire_refused_{0};
  std::atomic<std::uint64_t> telemetry_written_{0};
  std::atomic<std::uint64_t> events_written_{0};
  std::atomic<std::uint64_t> acks_written_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<std::uint64_t> reader_full_{0};        // this reader's count + reader_full_base_
  std::uint64_t reader_full_base_ = 0;               // counts of the readers deleted before (bridge thread)
  std::atomic<std::uint64_t> crl_reloads_{0};
  std::atomic<std::uint64_t> crl_reload_failures_{0};
  CrlWatch crl_;                    // bridge thread (and start()): the CRL since the participant was made
  MatchWatch tlm_match_;            // bridge thread: the telemetry writer's readers
  // Bridge thread: the command id each verified lane holds, the next lanes to give.
  std::uint64_t lane_cmd_[kAckLanesVerified] = {};
  bool lane_used_[kAckLanesVerified] = {};
  std::uint32_t next_verified_lane_ = 0;
  std::uint32_t next_refused_lane_ = 0;
  std::atomic<std::uint64_t> lanes_recycled_{0};
  std::atomic<std::uint64_t> lane_misses_{0};
  std::atomic<std::int64_t> drain_interval_max_ns_{0};
};

std::int64_t monotonic_now_ns() noexcept;

}  // namespace fsw::io::dds
