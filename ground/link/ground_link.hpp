// The ground end of the DDS link: one participant with, per expected spacecraft K, a subscriber
// in K's partition "spacecraft-K" with readers for its telemetry, events and acknowledgements,
// and a writer for telecommands (topics, partitions and QoS from fsw/io/dds/topics.hpp). Under
// DDS Security only fsw<K> may publish in partition K; a sample read there that claims another
// spacecraft id is refused and counted (partition_mismatches()), never handed on.
// With a CRL to watch (watch_crl(), the CRL of the DDS Security configuration), poll() looks at
// its mtime once a second (fsw/io/dds/crl_watch.hpp) and, when it changed, closes and reopens
// the participant with its endpoints, so that every fsw authenticates again against the new
// CRL: a revoked one is refused from then on. Whatever the console keeps (fleet, commands) is
// not here and survives; poll() hands on what the old readers received before it reopens (only
// what arrives during the reopen itself, milliseconds, is lost: best-effort samples).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/dds/crl_watch.hpp"
#include "io/dds/telecommand.hpp"
#include "io/dds/topics.hpp"

namespace ground {

using Telemetry = formation_ground_Telemetry;
using Event = formation_ground_Event;
using CommandAck = formation_ground_CommandAck;

// Followers the console keeps state for (fleet rows, per-follower limits and command counts):
// the fleet's maximum (sim [fleet], fsw/interfaces/fleet_size.hpp). Samples of further spacecraft are dropped.
inline constexpr std::size_t kMaxFollowers = fsw::io::dds::kMaxFollowers;

// Samples Cyclone refused at a reader's resource limits (fsw/io/dds/topics.hpp), per reader:
// telemetry (best effort: dropped), events and acks (reliable: delivered again later).
struct ReaderRejections {
  std::uint64_t telemetry = 0;
  std::uint64_t events = 0;
  std::uint64_t acks = 0;
};
// The same per-topic shape: samples read in spacecraft K's partition whose spacecraft id is not K.
using PartitionMismatches = ReaderRejections;

class GroundLink {
 public:
  GroundLink() = default;
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;
  ~GroundLink();

  // Before open(): the CRL file to watch (empty: none) and how often to look at it.
  void watch_crl(const std::string& path, std::int64_t period_ns = fsw::io::dds::kCrlCheckPeriodNs);
  // Creates the participant and endpoints: readers in the partition of each id of fleet (1 to
  // kMaxFollowers ids). Returns false (with a message) on failure.
  bool open(std::uint32_t domain_id, const std::vector<std::uint32_t>& fleet, std::string* error);
  void close();

  // Takes everything that arrived; calls the handlers once per valid sample, in arrival order per
  // topic. Then reopens the link if the CRL changed (a failed reopen leaves it closed, retried at
  // the next check): what the old readers held is handled before they go. Returns the number of
  // samples handled.
  int poll(const std::function<void(const Telemetry&)>& on_tlm,
           const std::function<void(const Event&)>& on_evt,
           const std::function<void(const CommandAck&)>& on_ack);
  // Blocks up to timeout_ms for data on any reader (sleeps that long while closed).
  void wait(int timeout_ms);

  // Number of flight command readers matched (0: a command sent now would be lost).
  int command_readers() const;
  // No command writer (DDS Security permissions of a viewer): send() always fails.
  bool read_only() const { return participant_ > 0 && cmd_writer_ <= 0; }
  bool send(const formation_ground_Telecommand& cmd);
  ReaderRejections rejections() const;  // since the first open(), reopens included
  const PartitionMismatches& partition_mismatches() const { return mismatched_; }  // likewise
  // Reopens after a CRL change, and those that failed (the last one's message).
  std::uint64_t crl_reloads() const { return crl_reloads_; }
  std::uint64_t crl_reload_failures() const { return crl_reload_failures_; }
  const std::string& crl_reload_error() const { return crl_reload_error_; }

 private:
  void check_crl();
  int take_everything(const std::function<void(const Telemetry&)>& on_tlm,
                      const std::function<void(const Event&)>& on_evt,
                      const std::function<void(const CommandAck&)>& on_ack);
  bool open_spacecraft(std::uint32_t id, std::int32_t tlm, std::int32_t evt, std::int32_t ack);

  // One expected spacecraft: its partition's subscriber and readers.
  struct Partition {
    std::uint32_t id = 0;
    std::int32_t tlm_reader = 0;
    std::int32_t evt_reader = 0;
    std::int32_t ack_reader = 0;
  };

  fsw::io::dds::CrlWatch crl_{"", 0};
  std::uint32_t domain_id_ = 0;
  std::uint64_t crl_reloads_ = 0;
  std::uint64_t crl_reload_failures_ = 0;
  std::string crl_reload_error_;
  ReaderRejections rejected_before_;  // counted by the readers of earlier opens (a reopen makes new ones)
  PartitionMismatches mismatched_;
  std::vector<std::uint32_t> fleet_;
  std::int32_t participant_ = 0;
  std::vector<Partition> partitions_;  // one per id of fleet_ while open
  std::int32_t cmd_writer_ = 0;
  std::int32_t waitset_ = 0;
};

}  // namespace ground
