// The follower's CAN bus as the flight software and the thruster drive electronics see it.
// This header is the C++ mirror of can/formation.dbc; tests/io/test_dbc_consistency checks
// the two against each other (and against cantools when it is installed).
#pragma once

#include <cstddef>
#include <cstdint>

namespace fsw::interfaces::can {

inline constexpr std::uint32_t kHeartbeatId = 0x080;    // FSW_HEARTBEAT
inline constexpr std::uint32_t kThrCmdBaseId = 0x100;   // THR_CMD_0 .. THR_CMD_5
inline constexpr std::size_t kNumThrusters = 12;
inline constexpr std::size_t kThrustersPerFrame = 2;
inline constexpr std::size_t kThrCmdFrames = kNumThrusters / kThrustersPerFrame;
inline constexpr std::uint8_t kFrameLength = 8;         // classic CAN, DLC 8 for every message

// Thrust signals: unsigned 24 bit, 1e-9 N per bit (1 nN), so 0 .. 16.777215 mN.
inline constexpr double kThrustLsbN = 1e-9;
inline constexpr std::uint32_t kThrustRawMax = 0xFFFFFFu;
inline constexpr double kThrustMaxEncodableN = kThrustLsbN * static_cast<double>(kThrustRawMax);

// Values of FSW_HEARTBEAT.Mode.
// THR_CMD byte 6: rolling counter in the low nibble, mode in the high nibble.
inline constexpr std::uint8_t kSeqModulo = 16;

enum class BusMode : std::uint8_t { kBoot = 0, kStandby = 1, kKeep = 2, kReconfig = 3, kSafe = 4 };

// The one place mode names are spelled (executive events, telecommand acks, console, CAN monitor).
constexpr const char* bus_mode_name(BusMode m) noexcept {
  switch (m) {
    case BusMode::kBoot: return "BOOT";
    case BusMode::kStandby: return "STANDBY";
    case BusMode::kKeep: return "KEEP";
    case BusMode::kReconfig: return "RECONFIG";
    case BusMode::kSafe: return "SAFE";
  }
  return "?";
}

// CRC-8/SAE-J1850 parameters (see the Crc signal comments in the DBC).
inline constexpr std::uint8_t kCrcPoly = 0x1D;
inline constexpr std::uint8_t kCrcInit = 0xFF;
inline constexpr std::uint8_t kCrcXorOut = 0xFF;

}  // namespace fsw::interfaces::can
