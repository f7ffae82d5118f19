// The follower's CAN bus as the flight software and the thruster drive electronics see it.
// This header is the C++ mirror of can/formation.dbc; the DBC check (tests/io/check_dbc.py,
// ctest io_dbc_matches_codec_cantools) decodes the codec's frames with cantools against it, and
// tests/unit/test_modes checks the mode coding against the DBC's VAL_ tables.
#pragma once

#include <cstddef>
#include <cstdint>

#include "interfaces/modes.hpp"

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

// The Mode signals carry fsw::interfaces::Mode (interfaces/modes.hpp, the one home of modes).

// CRC-8/SAE-J1850 parameters (see the Crc signal comments in the DBC).
inline constexpr std::uint8_t kCrcPoly = 0x1D;
inline constexpr std::uint8_t kCrcInit = 0xFF;
inline constexpr std::uint8_t kCrcXorOut = 0xFF;

}  // namespace fsw::interfaces::can
