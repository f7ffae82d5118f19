// Watches a writer's PUBLICATION_MATCHED status (Cyclone), polled by the thread that owns the
// writer. Under DDS Security a remote reader is matched only once authentication, access
// control and the exchange of crypto tokens with its participant are done, so the first match
// of the fsw's telemetry writer is the observable end of the console's handshake: it is
// announced once per participant on a file descriptor (the fsw: stderr, one line that
// tests/sil/sil_run.sh waits for before starting the plant) and the number of readers matched
// now goes into every telemetry sample. poll() makes no allocation (one status query and, at
// most once per participant, one write(2) of a line formatted on the stack).
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <cstdint>

namespace fsw::io::dds {

// The line announced, followed by " (spacecraft K, N readers)".
inline constexpr const char* kTelemetryMatchedLine = "fsw: ground: telemetry writer matched a reader";

class MatchWatch {
 public:
  // announce_fd < 0: nothing is written.
  MatchWatch(int announce_fd, std::uint32_t spacecraft_id) : fd_(announce_fd), spacecraft_id_(spacecraft_id) {}

  // A new writer (participant created or recreated): its first match is announced again.
  void reset() noexcept { announced_ = false; }
  // Owner thread: reads the writer's status; announces its first match.
  void poll(dds_entity_t writer) noexcept;
  // Any thread: readers matched at the last poll, and first matches announced so far.
  std::uint32_t current() const noexcept { return current_.load(std::memory_order_relaxed); }
  std::uint64_t announced() const noexcept { return announcements_.load(std::memory_order_relaxed); }

 private:
  void announce(std::uint32_t readers) noexcept;

  int fd_;
  std::uint32_t spacecraft_id_;
  bool announced_ = false;  // owner thread only
  std::atomic<std::uint32_t> current_{0};
  std::atomic<std::uint64_t> announcements_{0};
};

}  // namespace fsw::io::dds
