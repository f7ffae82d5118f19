#include "io/dds/telecommand.hpp"

#include <cmath>
#include <cstring>

namespace fsw::io::dds {

namespace {

bool all_finite(const Telecommand& c, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n && i < kNumArgs; ++i) {
    if (!std::isfinite(c.args[i])) {
      return false;
    }
  }
  return true;
}

bool in_range(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }

Verdict accept() noexcept { return Verdict{true, RejectReason::kNone}; }
Verdict reject(RejectReason r) noexcept { return Verdict{false, r}; }

std::size_t args_used(CommandKind k) noexcept {
  switch (k) {
    case CommandKind::kNoop: return 0;
    case CommandKind::kSetMode: return 1;
    case CommandKind::kSetRho0: return 1;
    case CommandKind::kSetGains: return 2;
    case CommandKind::kSetTarget: return 3;
    case CommandKind::kStartReconfig: return 2;
    case CommandKind::kRetireKey: return 1;
    case CommandKind::kCount: break;
  }
  return 0;
}

}  // namespace

Verdict validate_telecommand(const Telecommand& cmd, const FlightState& state,
                             const CommandLimits& limits) noexcept {
  if (static_cast<std::uint8_t>(cmd.kind) >= static_cast<std::uint8_t>(CommandKind::kCount)) {
    return reject(RejectReason::kUnknownKind);
  }
  if (!all_finite(cmd, args_used(cmd.kind))) {
    return reject(RejectReason::kNotFinite);
  }
  const auto& a = cmd.args;
  switch (cmd.kind) {
    case CommandKind::kNoop:
      return accept();
    case CommandKind::kSetMode: {
      if (a[0] != std::floor(a[0])) {
        return reject(RejectReason::kNotInteger);
      }
      if (!in_range(a[0], 0.0, static_cast<double>(interfaces::kModeCount - 1))) {
        return reject(RejectReason::kUnknownMode);
      }
      const auto to = static_cast<Mode>(static_cast<std::uint8_t>(a[0]));
      if (to == Mode::kBoot) {
        return reject(RejectReason::kTransitionNotAllowed);
      }
      if (to == Mode::kReconfig && !state.reconfig_available) {
        return reject(RejectReason::kNotAvailable);
      }
      if (to == state.mode) {
        return accept();  // already there: accepted, executes as a no-op
      }
      const bool allowed = interfaces::commanded_transition_allowed(state.mode, to, state.reconfig_available);
      if (!allowed) {
        return reject(state.mode == Mode::kBoot ? RejectReason::kModePrecondition
                                                : RejectReason::kTransitionNotAllowed);
      }
      return accept();
    }
    case CommandKind::kSetRho0:
      if (!in_range(a[0], limits.rho0_min_m, limits.rho0_max_m)) {
        return reject(RejectReason::kOutOfRange);
      }
      return interfaces::accepts_parameter_changes(state.mode) ? accept() : reject(RejectReason::kModePrecondition);
    case CommandKind::kSetGains:
      if (!in_range(a[0], limits.gain_min, limits.gain_max) || !in_range(a[1], limits.gain_min, limits.gain_max)) {
        return reject(RejectReason::kOutOfRange);
      }
      return interfaces::accepts_parameter_changes(state.mode) ? accept() : reject(RejectReason::kModePrecondition);
    case CommandKind::kSetTarget: {
      const double r = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
      if (!(r <= limits.target_max_m)) {
        return reject(RejectReason::kOutOfRange);
      }
      return interfaces::accepts_parameter_changes(state.mode) ? accept() : reject(RejectReason::kModePrecondition);
    }
    case CommandKind::kStartReconfig:
      if (!state.reconfig_available) {
        return reject(RejectReason::kNotAvailable);
      }
      if (!in_range(a[0], limits.reconfig_size_min_m, limits.reconfig_size_max_m) ||
          !in_range(a[1], limits.reconfig_duration_min_s, limits.reconfig_duration_max_s)) {
        return reject(RejectReason::kOutOfRange);
      }
      return (state.mode == Mode::kStandby || state.mode == Mode::kKeep) ? accept()
                                                                          : reject(RejectReason::kModePrecondition);
    case CommandKind::kRetireKey:  // a key id: a whole number, 1 .. 2^32 - 1
      if (a[0] != std::floor(a[0])) {
        return reject(RejectReason::kNotInteger);
      }
      return in_range(a[0], 1.0, 4294967295.0) ? accept() : reject(RejectReason::kOutOfRange);
    case CommandKind::kCount:
      break;
  }
  return reject(RejectReason::kUnknownKind);
}

RejectReason decode_telecommand(const formation_ground_Telecommand& wire, Telecommand* out) noexcept {
  if (wire.kind >= static_cast<std::uint8_t>(CommandKind::kCount)) {
    return RejectReason::kUnknownKind;
  }
  if (std::memchr(wire.origin, '\0', sizeof(wire.origin)) == nullptr) {
    return RejectReason::kMalformed;
  }
  Telecommand c{};
  c.spacecraft_id = wire.spacecraft_id;
  c.cmd_id = wire.cmd_id;
  c.kind = static_cast<CommandKind>(wire.kind);
  for (std::size_t i = 0; i < kNumArgs; ++i) {
    c.args[i] = wire.args[i];
  }
  c.key_id = wire.key_id;
  c.auth_seq = wire.seq;
  *out = c;
  return RejectReason::kNone;
}

}  // namespace fsw::io::dds
