#include "security/durable_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace fsw::security {

namespace {

// The directory of path, into dir (the rename is durable once the directory is synced).
bool directory_of(const char* path, char* dir, std::size_t cap) noexcept {
  const int n = std::snprintf(dir, cap, "%s", path);
  if (n < 0 || static_cast<std::size_t>(n) >= cap) {
    return false;
  }
  char* slash = std::strrchr(dir, '/');
  if (slash == nullptr) {
    std::snprintf(dir, cap, ".");
  } else if (slash == dir) {
    slash[1] = '\0';
  } else {
    *slash = '\0';
  }
  return true;
}

bool sync_directory_of(const char* path) noexcept {
  char dir[kDurablePathMax];
  if (!directory_of(path, dir, sizeof dir)) {
    return false;
  }
  const int dfd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) {
    return false;
  }
  const bool synced = ::fsync(dfd) == 0;
  return ::close(dfd) == 0 && synced;
}

}  // namespace

bool replace_file_durably(const char* path, const char* data, std::size_t len) noexcept {
  char tmp[kDurablePathMax];
  const int n = std::snprintf(tmp, sizeof tmp, "%s.tmp", path);
  if (n < 0 || static_cast<std::size_t>(n) >= sizeof tmp) {
    return false;
  }
  if (::unlink(tmp) != 0 && errno != ENOENT) {
    return false;
  }
  const int fd = ::open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) {
    return false;
  }
  const bool written = ::write(fd, data, len) == static_cast<ssize_t>(len) && ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!written || !closed || ::rename(tmp, path) != 0) {
    (void)::unlink(tmp);
    return false;
  }
  return sync_directory_of(path);
}

ReadResult read_small_file(const char* path, bool follow_links, char* buf, std::size_t cap, std::size_t* len,
                           struct stat* st) noexcept {
  // O_NONBLOCK: opening a FIFO would otherwise wait for a writer, for ever.
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC | O_NONBLOCK | (follow_links ? 0 : O_NOFOLLOW));
  if (fd < 0) {
    return errno == ELOOP && !follow_links ? ReadResult::kNotRegular : ReadResult::kCannotOpen;
  }
  if (::fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
    ::close(fd);
    return ReadResult::kNotRegular;
  }
  std::size_t used = 0;
  bool failed = false;
  for (int i = 0; i < 64 && used + 1 < cap; ++i) {  // bounded: a small file in a few reads
    const ssize_t r = ::read(fd, buf + used, cap - 1 - used);
    failed = r < 0;
    if (r <= 0) {
      break;
    }
    used += static_cast<std::size_t>(r);
  }
  char extra = 0;
  const bool too_big = !failed && used + 1 >= cap && ::read(fd, &extra, 1) > 0;
  ::close(fd);
  buf[used] = '\0';
  *len = used;
  if (failed) {
    return ReadResult::kReadError;
  }
  return too_big ? ReadResult::kTooBig : ReadResult::kOk;
}

// Bounded: the overflow check stops it within 20 digits.
bool parse_decimal(const char** p, std::uint64_t max, std::uint64_t* out) noexcept {
  const char* s = *p;
  std::uint64_t v = 0;
  while (*s >= '0' && *s <= '9') {
    const auto d = static_cast<std::uint64_t>(*s - '0');
    if (v > (max - d) / 10) {
      return false;
    }
    v = v * 10 + d;
    ++s;
  }
  if (s == *p) {
    return false;
  }
  *p = s;
  *out = v;
  return true;
}

const char* read_result_text(ReadResult r, int open_errno) noexcept {
  switch (r) {
    case ReadResult::kOk: return "read";
    case ReadResult::kCannotOpen: return open_errno == ENOENT ? "missing" : "unreadable";
    case ReadResult::kNotRegular: return "not a regular file (a directory, device, FIFO or symbolic link)";
    case ReadResult::kTooBig: return "too big";
    case ReadResult::kReadError: return "unreadable (read error)";
  }
  return "unreadable";
}

}  // namespace fsw::security
