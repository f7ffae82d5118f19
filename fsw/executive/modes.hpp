// Flight modes and their transitions. Every transition (and every refused request) is an event
// in a bounded log; nothing here allocates.
//   BOOT -> STANDBY            (initialisation complete)
//   STANDBY -> KEEP            (command)
//   STANDBY/KEEP -> SAFE       (command, or fault: stale sensor data, repeated law failures)
//   KEEP -> STANDBY            (command)
//   STANDBY/KEEP -> RECONFIG   (command; only when a reconfiguration plan is configured)
//   RECONFIG -> STANDBY        (command, or the manoeuvre's end time reached)
//   RECONFIG -> SAFE           (command, or fault, as for KEEP)
//   SAFE -> STANDBY            (command only: leaving SAFE needs a decision on the ground)
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "interfaces/modes.hpp"

namespace fsw::executive {

using Mode = interfaces::Mode;
constexpr const char* to_string(Mode m) { return interfaces::mode_name(m); }

enum class ModeReason : std::uint8_t {
  kInit = 0,
  kCommand,
  kStaleSensor,
  kGncFailure,
  kRefused,   // event for a refused request
  kComplete,  // RECONFIG: manoeuvre end time reached
};
const char* to_string(ModeReason r);

struct ModeEvent {
  std::uint64_t cycle = 0;
  Mode from = Mode::kBoot;
  Mode to = Mode::kBoot;
  ModeReason reason = ModeReason::kInit;
};

class ModeManager {
 public:
  static constexpr std::size_t kEventLogDepth = 32;

  Mode mode() const { return mode_; }
  static bool allowed(Mode from, Mode to);
  // Returns true if the transition happened (a request for the current mode is a no-op: true).
  bool request(Mode to, ModeReason why, std::uint64_t cycle);
  // RECONFIG is entered only when a plan exists (set by GncCycle::init).
  void set_reconfig_available(bool a) { reconfig_available_ = a; }
  bool reconfig_available() const { return reconfig_available_; }

  std::uint32_t transitions() const { return transitions_; }
  std::uint32_t refused() const { return refused_; }
  // Events not yet taken by the housekeeping task (oldest first); at most kEventLogDepth kept.
  bool pop_event(ModeEvent* e);
  std::uint32_t events_lost() const { return events_lost_; }

 private:
  void log(const ModeEvent& e);
  Mode mode_ = Mode::kBoot;
  std::array<ModeEvent, kEventLogDepth> events_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  std::uint32_t transitions_ = 0;
  std::uint32_t refused_ = 0;
  std::uint32_t events_lost_ = 0;
  bool reconfig_available_ = false;
};

}  // namespace fsw::executive
