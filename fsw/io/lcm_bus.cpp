#include "io/lcm_bus.hpp"

#include <poll.h>

#include <cstring>
#include <ctime>

namespace fsw::io {

bool lcm_url_is_local(const char* url) {
  if (url == nullptr) {
    return false;
  }
  if (std::strncmp(url, "memq://", 7) == 0) {
    return true;
  }
  if (std::strncmp(url, "udpm://", 7) != 0) {
    return false;
  }
  const char* ttl = std::strstr(url, "ttl=");
  if (ttl == nullptr) {
    return false;  // LCM's default TTL is 0, but we insist on saying so explicitly
  }
  return ttl[4] == '0' && (ttl[5] == '\0' || ttl[5] == '&');
}

LcmBus::~LcmBus() { close(); }

bool LcmBus::open(const char* url) {
  close();
  if (!lcm_url_is_local(url)) {
    return false;
  }
  lcm_ = lcm_create(url);
  return lcm_ != nullptr;
}

void LcmBus::close() {
  if (lcm_ != nullptr) {
    lcm_destroy(lcm_);
    lcm_ = nullptr;
  }
}

int LcmBus::poll(std::int64_t timeout_us) {
  if (lcm_ == nullptr) {
    ++errors_;
    return -1;
  }
  const int fd = lcm_get_fileno(lcm_);
  int dispatched = 0;
  std::int64_t wait_us = timeout_us < 0 ? 0 : timeout_us;
  // Bounded: at most 256 messages per call, so a flood cannot starve the caller.
  for (int i = 0; i < 256; ++i) {
    pollfd p{fd, POLLIN, 0};
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wait_us / 1000000);
    ts.tv_nsec = static_cast<long>((wait_us % 1000000) * 1000);
    const int r = ::ppoll(&p, 1, &ts, nullptr);
    if (r < 0) {
      ++errors_;
      return -1;
    }
    if (r == 0) {
      break;
    }
    if (lcm_handle(lcm_) != 0) {
      ++errors_;
      return -1;
    }
    ++dispatched;
    wait_us = 0;  // after the first message, only drain what is already there
  }
  return dispatched;
}

}  // namespace fsw::io
