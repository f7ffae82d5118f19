// Telecommands from the ground: the decoded form the control thread sees, the staged
// verification vocabulary (received -> accepted/rejected -> executed/failed, or timed out on the
// ground), and the validator. Pure functions on fixed-size data: no heap, no exceptions.
// A command the validator rejects must change nothing.
#pragma once

#include <array>
#include <cstdint>

#include "interfaces/modes.hpp"

extern "C" {
#include "formation_ground.h"
}

namespace fsw::io::dds {

using Mode = interfaces::Mode;

enum class CommandKind : std::uint8_t {
  kNoop = 0,
  kSetMode = 1,        // args[0]: mode (bus coding)
  kSetRho0 = 2,        // args[0]: PCO radius rho0, m
  kSetGains = 3,       // args[0]: alpha, args[1]: beta (Baumgarte, every constraint row)
  kSetTarget = 4,      // args[0..2]: pointing target offset from the leader's centre, ECI, m
  kStartReconfig = 5,  // args[0]: target ellipse size, m; args[1]: to end within this many s
  kCount = 6,
};

enum class Stage : std::uint8_t {
  kReceived = 0,
  kAccepted = 1,
  kRejected = 2,
  kExecuted = 3,
  kFailed = 4,
  kTimedOut = 5,  // declared by the ground when no final stage arrives in time
};

enum class RejectReason : std::uint8_t {
  kNone = 0,
  kUnknownKind,
  kNotFinite,
  kOutOfRange,
  kNotInteger,         // a mode argument that is not a whole number
  kUnknownMode,
  kTransitionNotAllowed,
  kModePrecondition,   // the command is not allowed in the current mode
  kNotAvailable,       // not available in this configuration (e.g. reconfiguration without its vehicle)
  kMalformed,          // wire sample with an unterminated string
  kQueueFull,          // the flight command queue was full: the command was dropped
  kExecutionRefused,   // accepted, but the executive could not carry it out (failed stage)
  kCount,
};

constexpr std::size_t kNumArgs = 6;

struct Telecommand {
  std::uint32_t spacecraft_id = 0;
  std::uint64_t cmd_id = 0;
  CommandKind kind = CommandKind::kNoop;
  std::array<double, kNumArgs> args{};
};

// What the validator needs to know about the flight software at the time of the command.
struct FlightState {
  Mode mode = Mode::kBoot;
  bool reconfig_available = false;  // the reconfiguration law is wired into the executive
};

// Accepted ranges (inclusive).
struct CommandLimits {
  double rho0_min_m = 200.0;
  double rho0_max_m = 10000.0;
  double gain_min = 1e-6;       // alpha, beta > 0: the Baumgarte error dynamics stay stable
  double gain_max = 1.0;
  double target_max_m = 1e9;    // |position| of the pointing target
  double reconfig_size_min_m = 100.0;
  double reconfig_size_max_m = 10000.0;
  double reconfig_duration_min_s = 60.0;
  double reconfig_duration_max_s = 86400.0;
};

struct Verdict {
  bool accepted = false;
  RejectReason reason = RejectReason::kNone;
};

Verdict validate_telecommand(const Telecommand& cmd, const FlightState& state,
                             const CommandLimits& limits = CommandLimits{}) noexcept;

// Wire sample -> decoded command. Checks the kind and that the origin string is terminated;
// ranges are the validator's job. Returns kNone on success (then *out is written).
RejectReason decode_telecommand(const formation_ground_Telecommand& wire, Telecommand* out) noexcept;

const char* to_string(CommandKind k) noexcept;
const char* to_string(Stage s) noexcept;
const char* to_string(RejectReason r) noexcept;

}  // namespace fsw::io::dds
