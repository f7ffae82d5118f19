// The flight modes: the one place they are defined. The enumeration is the coding of the
// FSW_HEARTBEAT.Mode and THR_CMD_*.Mode signals (VAL_ tables of can/formation.dbc; Python tools
// read the codes from there), of the telemetry's mode byte and of SET_MODE's argument.
// The transition table, which modes accept parameter changes and the names are data here; the
// executive's ModeManager, the telecommand validator, the console, can-monitor and the plant
// read them from this header and nowhere else. tests/unit/test_modes checks the table and the
// names against the DBC.
//
//   from \ to   BOOT STANDBY KEEP RECONFIG SAFE
//   BOOT         -     A      -      -      F      A: automatic (initialisation complete)
//   STANDBY      -     -      C      C*     C F    C: by command
//   KEEP         -     C      -      C*     C F    F: by a fault response (stale sensor data,
//   RECONFIG     -     C A    -      -      C F       repeated control-law failures)
//   SAFE         -     C      -      -      -      *: only with a reconfiguration vehicle
// RECONFIG -> STANDBY is also automatic at the manoeuvre's end time. SAFE is left only by a
// command: leaving it needs a decision on the ground. BOOT is never entered or left by command.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace fsw::interfaces {

enum class Mode : std::uint8_t { kBoot = 0, kStandby = 1, kKeep = 2, kReconfig = 3, kSafe = 4 };

inline constexpr std::size_t kModeCount = 5;

struct ModeInfo {
  Mode mode;
  const char* name;              // as in the DBC's VAL_ tables
  const char* command_word;      // what an operator types ("mode keep"); nullptr: not commandable
  bool accepts_parameter_changes;  // rho0, gains and target may be changed in this mode
  // Transitions out of this mode, by destination code: any request (command or the executive's
  // own fault responses and end-of-manoeuvre), subject to reconfiguration availability.
  std::array<bool, kModeCount> to;
};

// Index = mode code. Parameter changes are refused in BOOT (nothing is configured yet) and in
// RECONFIG (the reconfiguration law owns the geometry then).
inline constexpr std::array<ModeInfo, kModeCount> kModeTable{{
    //                                         to: BOOT  STBY   KEEP   RECFG  SAFE
    {Mode::kBoot, "BOOT", nullptr, false, {false, true, false, false, true}},
    {Mode::kStandby, "STANDBY", "standby", true, {false, false, true, true, true}},
    {Mode::kKeep, "KEEP", "keep", true, {false, true, false, true, true}},
    {Mode::kReconfig, "RECONFIG", "reconfig", false, {false, true, false, false, true}},
    {Mode::kSafe, "SAFE", "safe", true, {false, true, false, false, false}},
}};

constexpr std::size_t mode_index(Mode m) noexcept { return static_cast<std::size_t>(m); }

constexpr bool is_valid_mode_code(std::uint64_t code) noexcept { return code < kModeCount; }

constexpr const ModeInfo& mode_info(Mode m) noexcept {
  return kModeTable[mode_index(m) < kModeCount ? mode_index(m) : 0];
}

constexpr const char* mode_name(Mode m) noexcept {
  return mode_index(m) < kModeCount ? kModeTable[mode_index(m)].name : "?";
}

// The table's transition, before availability: RECONFIG needs a reconfiguration vehicle.
constexpr bool transition_in_table(Mode from, Mode to) noexcept {
  return mode_index(from) < kModeCount && mode_index(to) < kModeCount && kModeTable[mode_index(from)].to[mode_index(to)];
}

constexpr bool transition_allowed(Mode from, Mode to, bool reconfig_available) noexcept {
  return transition_in_table(from, to) && (to != Mode::kReconfig || reconfig_available);
}

// A ground command may not enter or leave BOOT (initialisation ends it by itself).
constexpr bool commanded_transition_allowed(Mode from, Mode to, bool reconfig_available) noexcept {
  return from != Mode::kBoot && to != Mode::kBoot && transition_allowed(from, to, reconfig_available);
}

constexpr bool accepts_parameter_changes(Mode m) noexcept {
  return mode_index(m) < kModeCount && kModeTable[mode_index(m)].accepts_parameter_changes;
}

// Name (either spelling: "KEEP" or "keep") -> mode. False if no mode has that name.
constexpr bool mode_from_name(std::string_view name, Mode* out) noexcept {
  for (const ModeInfo& i : kModeTable) {
    const std::string_view upper(i.name);
    const bool word = i.command_word != nullptr && name == std::string_view(i.command_word);
    if (name == upper || word) {
      *out = i.mode;
      return true;
    }
  }
  return false;
}

static_assert(kModeTable[0].mode == Mode::kBoot && kModeTable[4].mode == Mode::kSafe,
              "kModeTable is indexed by the mode code");

}  // namespace fsw::interfaces
