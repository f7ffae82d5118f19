// A classic CAN frame, independent of the Linux headers so that the codec is portable and
// fuzzable. Mirrors struct can_frame: 11-bit (or 29-bit extended) id, DLC 0..8, 8 data bytes.
#pragma once

#include <array>
#include <cstdint>

namespace fsw::io {

struct CanFrame {
  std::uint32_t id = 0;        // identifier without flag bits
  std::uint8_t dlc = 0;        // data length code, 0..8
  bool extended = false;       // 29-bit identifier
  bool remote = false;         // remote transmission request
  bool error = false;          // error frame
  std::array<std::uint8_t, 8> data{};
};

}  // namespace fsw::io
