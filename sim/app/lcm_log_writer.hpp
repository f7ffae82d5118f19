// LCM event log (lcm-logplayer readable). Timestamps are simulation time, so that the same seed
// and configuration give a bit-identical log.
#pragma once

#include <lcm/eventlog.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace fsw::sim {

class LcmLogWriter {
 public:
  LcmLogWriter() = default;
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;
  ~LcmLogWriter() { close(); }

  // An empty path: no log (every write is a no-op).
  bool open(const std::string& path) {
    if (path.empty()) return true;
    log_ = lcm_eventlog_create(path.c_str(), "w");
    return log_ != nullptr;
  }
  void close() {
    if (log_ != nullptr) {
      lcm_eventlog_destroy(log_);
      log_ = nullptr;
    }
  }
  template <typename T>
  void write(const char* channel, double t, const T& msg, int (*encode)(void*, int, int, const T*),
             int (*size)(const T*)) {
    if (log_ == nullptr) return;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(size(&msg)));
    const int n = encode(buf.data(), 0, static_cast<int>(buf.size()), &msg);
    if (n < 0) return;
    lcm_eventlog_event_t ev{};
    ev.eventnum = n_++;
    ev.timestamp = static_cast<std::int64_t>(std::llround(t * 1e6));
    ev.channellen = static_cast<std::int32_t>(std::strlen(channel));
    ev.datalen = n;
    ev.channel = const_cast<char*>(channel);
    ev.data = buf.data();
    (void)lcm_eventlog_write_event(log_, &ev);
  }
  // Called once per step: what is recorded stays readable if we are killed.
  void flush() {
    if (log_ != nullptr) std::fflush(log_->f);
  }

 private:
  lcm_eventlog_t* log_ = nullptr;
  std::int64_t n_ = 0;
};

}  // namespace fsw::sim
