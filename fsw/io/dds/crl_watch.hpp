// Watches the CRL file of the DDS Security configuration (transport_security.hpp) for a change,
// by its modification time, at most once per period. Cyclone's authentication plugin reads the
// CRL only when a participant is created, so whoever owns a participant (the fsw's DdsBridge,
// the console's GroundLink) recreates it when changed() says so: every remote participant then
// authenticates again against the new CRL. The path is copied at construction; loaded(),
// changed() and reload_failed() make no allocation and at most one stat() each.
#pragma once

#include <cstdint>
#include <string>

namespace fsw::io::dds {

// How often an owner looks at the CRL's mtime: a revocation takes effect within about this.
inline constexpr std::int64_t kCrlCheckPeriodNs = 1'000'000'000;

class CrlWatch {
 public:
  // path empty: nothing to watch (changed() is always false).
  CrlWatch(const std::string& path, std::int64_t period_ns) : path_(path), period_ns_(period_ns) {}

  bool enabled() const noexcept { return !path_.empty(); }
  // Records the CRL's current mtime and schedules the next check a period after now_ns. Called
  // just BEFORE creating the participant: a change while it is created is seen at that check.
  void loaded(std::int64_t now_ns) noexcept;
  // The participant could not be recreated: changed() is true again at the next check.
  void reload_failed() noexcept { pending_ = true; }
  // Once per period: true if the mtime differs from loaded()'s (or a reload failed).
  bool changed(std::int64_t now_ns) noexcept;

 private:
  std::string path_;
  std::int64_t period_ns_;
  std::int64_t mtime_ns_ = 0;      // at loaded(); -1: the file could not be read then
  std::int64_t next_check_ns_ = 0;
  bool pending_ = false;           // a changed CRL not yet in effect
};

}  // namespace fsw::io::dds
