#include "io/dds/match_watch.hpp"

#include <unistd.h>

#include <cstdio>

namespace fsw::io::dds {

void MatchWatch::poll(dds_entity_t writer) noexcept {
  dds_publication_matched_status_t st{};
  if (writer <= 0 || dds_get_publication_matched_status(writer, &st) != DDS_RETCODE_OK) {
    return;
  }
  current_.store(st.current_count, std::memory_order_relaxed);
  if (!announced_ && st.current_count > 0) {
    announced_ = true;
    announce(st.current_count);
  }
}

void MatchWatch::announce(std::uint32_t readers) noexcept {
  announcements_.fetch_add(1, std::memory_order_relaxed);
  if (fd_ < 0) {
    return;
  }
  char line[128];
  const int n = std::snprintf(line, sizeof line, "%s (spacecraft %u, %u readers)\n", kTelemetryMatchedLine,
                              spacecraft_id_, readers);
  if (n > 0) {
    // One write of the whole line: not interleaved with the control thread's stdio lines.
    [[maybe_unused]] const ssize_t w = ::write(fd_, line, static_cast<std::size_t>(n) < sizeof line ? static_cast<std::size_t>(n) : sizeof line - 1);
  }
}

}  // namespace fsw::io::dds
