// The plant's check of the fsw statuses (formation_fsw_status_t on FSW_STATUS / FSW_STATUS_K)
// it reads from the LCM bus, where any process on this host may publish. A status is taken (by
// the lockstep, the plant's record, the log and the reports) only if
//   1. its fields are in range: every float finite and of a physical size, the mode and GNC
//      status codes defined, the counters and the cycle time not negative, the cycle time no
//      longer than the longest step timeout, and t the time of its step (step * dt, as the plant
//      sent it in the packet the status answers);
//   2. its step is one the lockstep waits for: not past the step being waited for (the fsw has
//      no such packet yet), and its step's log block still open -- the current step, and with
//      status_lag 1 the previous one (step k closes on command set k and status k - 1);
//   3. its step's command set has come (the fsw sends a step's status after its frames);
//   4. no status of that step has been taken yet: at most one per follower and step.
// Anything else is refused and counted per reason (summary: fsw_status_refused, per follower;
// a line in sim.log), never waited on. docs/sil.md, "Validation".
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

extern "C" {
#include "formation_fsw_status_t.h"
}

namespace fsw::sim {

enum class StatusRefusal : std::uint8_t {
  kInvalid,       // a field out of range (1.)
  kAhead,         // a step past the one being waited for (2.)
  kStale,         // a step whose block is written (or, before the run, never opened) (2.)
  kDuplicate,     // its step's status was already taken (4.)
  kNoCommandSet,  // its step's command set had not come (3.)
  kLost,          // its follower is LOST: the lockstep waits for nothing from it
  kMalformed,     // not a formation_fsw_status_t (size or decoding), counted by the LCM inbox
  kOverflow,      // the LCM inbox was full (a flood between two polls), counted there
  kCount,
};

// The reason's key in the summary ("invalid", "ahead", ...).
const char* to_key(StatusRefusal r);

struct StatusRefusals {
  std::array<std::int64_t, static_cast<std::size_t>(StatusRefusal::kCount)> n{};

  void count(StatusRefusal r) { ++n[static_cast<std::size_t>(r)]; }
  void set(StatusRefusal r, std::int64_t v) { n[static_cast<std::size_t>(r)] = v; }
  std::int64_t operator[](StatusRefusal r) const { return n[static_cast<std::size_t>(r)]; }
  std::int64_t total() const;
  nlohmann::json json() const;  // {"total": .., "invalid": .., ...}
  std::string line() const;     // "invalid 3, ahead 5, ..."
};

// 1. above; dt: the run's step (s).
bool status_fields_valid(const formation_fsw_status_t& st, double dt);

// The log block of the status's step as the check sees it (the runner's ring slot of that step).
struct StatusSlot {
  bool open = false;          // not yet written: its status is still waited for
  std::int64_t step = 0;      // the step the slot holds (another step: that one's is written)
  bool command_set = false;   // the step's command set came
  bool status_in = false;     // a status of the step was taken
};

// The verdict on a status while the lockstep waits for step `current` (packet numbering):
// nothing (take it) or why it is refused.
std::optional<StatusRefusal> judge_status(const formation_fsw_status_t& st, double dt, std::int64_t current,
                                          const StatusSlot& slot);

}  // namespace fsw::sim
