#include "io/lcm_bus.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cstring>
#include <string_view>
#include <ctime>

namespace fsw::io {

namespace {

constexpr std::size_t kMaxUrlLength = 256;

bool all_digits(std::string_view v) {
  if (v.empty() || v.size() > 9) {
    return false;
  }
  for (char c : v) {
    if (c < '0' || c > '9') {
      return false;
    }
  }
  return true;
}

// The udpm query string, parsed the way LCM applies it (key=value pairs separated by '&', a
// later pair overriding an earlier one): only the keys LCM's udpm provider knows, each at most
// once, and ttl given explicitly as exactly "0". A substring search ("ttl=0" anywhere) would
// let "?ttl=0&ttl=1" or "?xttl=0&ttl=5" through with an effective TTL of 1 or 5.
bool udpm_query_is_local(std::string_view query) {
  bool have_ttl = false;
  bool have_buf = false;
  for (std::size_t pairs = 0; pairs < 8; ++pairs) {  // bounded: LCM knows two keys
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (eq == std::string_view::npos) {
      return false;
    }
    const std::string_view key = pair.substr(0, eq);
    const std::string_view value = pair.substr(eq + 1);
    if (key == "ttl" && !have_ttl && value == "0") {
      have_ttl = true;
    } else if (key == "recv_buf_size" && !have_buf && all_digits(value)) {
      have_buf = true;
    } else {
      return false;  // unknown key, repeated key, or a ttl other than 0
    }
    if (amp == std::string_view::npos) {
      return have_ttl;  // LCM's default TTL is 0, but we insist on saying so explicitly
    }
    query.remove_prefix(amp + 1);
  }
  return false;
}

}  // namespace

bool lcm_url_is_local(const char* url) {
  if (url == nullptr) {
    return false;
  }
  const std::string_view u(url, ::strnlen(url, kMaxUrlLength + 1));
  if (u.size() > kMaxUrlLength) {
    return false;
  }
  if (u == "memq://") {
    return true;
  }
  constexpr std::string_view kUdpm = "udpm://";
  if (u.substr(0, kUdpm.size()) != kUdpm) {
    return false;
  }
  const std::size_t q = u.find('?');
  if (q == std::string_view::npos) {
    return false;
  }
  const std::string_view address = u.substr(kUdpm.size(), q - kUdpm.size());
  if (address.find_first_of("&=?#") != std::string_view::npos) {
    return false;
  }
  return udpm_query_is_local(u.substr(q + 1));
}

LcmBus::~LcmBus() { close(); }

bool LcmBus::open(const char* url) {
  close();
  if (!lcm_url_is_local(url)) {
    return false;
  }
  lcm_ = lcm_create(url);
  if (lcm_ == nullptr) {
    return false;
  }
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) {
    close();
    return false;
  }
  return true;
}

void LcmBus::close() {
  if (lcm_ != nullptr) {
    lcm_destroy(lcm_);
    lcm_ = nullptr;
  }
  if (wake_fd_ >= 0) {
    (void)::close(wake_fd_);
    wake_fd_ = -1;
  }
}

void LcmBus::wake() {
  if (wake_fd_ >= 0) {
    const std::uint64_t one = 1;
    (void)!::write(wake_fd_, &one, sizeof one);  // EAGAIN (counter full) still leaves it readable
  }
}

void LcmBus::drain_wake() {
  std::uint64_t count = 0;
  (void)!::read(wake_fd_, &count, sizeof count);  // non-blocking: resets the counter
}

int LcmBus::poll(std::int64_t timeout_us) {
  if (lcm_ == nullptr) {
    ++errors_;
    return -1;
  }
  const int fd = lcm_get_fileno(lcm_);
  int dispatched = 0;
  std::int64_t wait_us = timeout_us < 0 ? 0 : timeout_us;
  // Bounded: a flood cannot starve the caller.
  for (std::size_t i = 0; i < kMaxDispatchPerPoll; ++i) {
    pollfd p[2] = {{fd, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wait_us / 1000000);
    ts.tv_nsec = static_cast<long>((wait_us % 1000000) * 1000);
    const int r = ::ppoll(p, 2, &ts, nullptr);
    if (r < 0) {
      ++errors_;
      return -1;
    }
    if ((p[1].revents & POLLIN) != 0) {
      drain_wake();  // woken: the caller decides (e.g. the executive sees its stop flag)
      break;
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
