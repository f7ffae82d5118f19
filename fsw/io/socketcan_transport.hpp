// SocketCAN raw-socket endpoint (Linux). open() reports precisely why a bus is unusable so that
// callers and tests can tell "this kernel has no CAN" from "no such interface".
#pragma once

#include <cstdint>

#include "io/can_transport.hpp"

namespace fsw::io {

enum class OpenStatus : std::uint8_t {
  kOk = 0,
  kNoCanSupport,     // socket(PF_CAN) failed: kernel without CAN / can-raw
  kNoInterface,      // no interface of that name
  kNameTooLong,
  kBindFailed,
  kSocketOptionFailed,
};
const char* to_string(OpenStatus s);

class SocketCanTransport final : public CanTransport {
 public:
  SocketCanTransport() = default;
  ~SocketCanTransport() override;

  // Opens a non-blocking raw socket bound to ifname. receive_own: also receive this socket's
  // own transmissions (off by default, as on a real bus).
  OpenStatus open(const char* ifname, bool receive_own = false);
  void close();
  bool is_open() const { return fd_ >= 0; }

  TxStatus send(const CanFrame& frame) override;
  RxStatus receive(CanFrame* frame, std::int64_t timeout_us) override;
  const TransportCounters& counters() const override { return counters_; }

 private:
  int fd_ = -1;
  TransportCounters counters_{};
};

// True when the kernel offers PF_CAN raw sockets at all (probe for tests).
bool socketcan_supported();

}  // namespace fsw::io
