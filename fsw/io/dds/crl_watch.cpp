#include "io/dds/crl_watch.hpp"

#include <sys/stat.h>

namespace fsw::io::dds {

namespace {

// The file's modification time (ns), -1 if it cannot be read.
std::int64_t file_mtime_ns(const std::string& path) noexcept {
  struct stat st{};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return -1;
  return static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

}  // namespace

void CrlWatch::loaded(std::int64_t now_ns) noexcept {
  mtime_ns_ = file_mtime_ns(path_);
  next_check_ns_ = now_ns + period_ns_;
  pending_ = false;
}

bool CrlWatch::changed(std::int64_t now_ns) noexcept {
  if (path_.empty() || now_ns < next_check_ns_) {
    return false;
  }
  next_check_ns_ = now_ns + period_ns_;
  return pending_ || file_mtime_ns(path_) != mtime_ns_;
}

}  // namespace fsw::io::dds
