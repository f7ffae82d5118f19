// A CAN bus endpoint. Implementations: SocketCAN (Linux raw socket on can0/vcan0), an in-process
// loopback bus (tests, single-process SIL) and the bus carried over LCM (hosts without CAN).
// send() never blocks; receive() waits at most timeout_us. Every failure is counted.
#pragma once

#include <cstdint>

#include "io/can_frame.hpp"

namespace fsw::io {

enum class TxStatus : std::uint8_t { kOk = 0, kBusy, kInvalidFrame, kError, kClosed };
enum class RxStatus : std::uint8_t { kFrame = 0, kTimeout, kDropped, kError, kClosed };

struct TransportCounters {
  std::uint32_t tx_ok = 0;
  std::uint32_t tx_busy = 0;       // queue/socket buffer full, frame not sent
  std::uint32_t tx_invalid = 0;    // frame rejected before sending (DLC > 8, id too large)
  std::uint32_t tx_error = 0;
  std::uint32_t rx_ok = 0;
  std::uint32_t rx_dropped = 0;    // malformed or overflowed frames discarded on receive
  std::uint32_t rx_error = 0;
};

class CanTransport {
 public:
  CanTransport() = default;
  CanTransport(const CanTransport&) = delete;
  CanTransport& operator=(const CanTransport&) = delete;
  virtual ~CanTransport() = default;

  virtual TxStatus send(const CanFrame& frame) = 0;
  virtual RxStatus receive(CanFrame* frame, std::int64_t timeout_us) = 0;
  virtual const TransportCounters& counters() const = 0;
};

// Checks what every transport checks before sending.
constexpr bool frame_is_sendable(const CanFrame& f) {
  if (f.dlc > 8) return false;
  if (f.error) return false;
  return f.extended ? f.id <= 0x1FFFFFFFu : f.id <= 0x7FFu;
}

}  // namespace fsw::io
