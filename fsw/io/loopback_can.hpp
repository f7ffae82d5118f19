// In-process CAN bus for tests and single-process simulations: a broadcast medium with a
// bounded receive queue per endpoint (no heap after construction, single-threaded use).
// A frame sent by one endpoint is queued at every other endpoint (like CAN, a node does not
// receive its own frames). A full queue drops the frame for that endpoint and counts it.
#pragma once

#include <array>
#include <cstddef>

#include "io/can_transport.hpp"

namespace fsw::io {

class LoopbackCanBus;

class LoopbackCanEndpoint final : public CanTransport {
 public:
  static constexpr std::size_t kQueueDepth = 64;

  TxStatus send(const CanFrame& frame) override;
  // Never waits: the bus is in-process, so a frame is either queued already or not coming.
  RxStatus receive(CanFrame* frame, std::int64_t timeout_us) override;
  const TransportCounters& counters() const override { return counters_; }
  std::size_t pending() const { return count_; }

 private:
  friend class LoopbackCanBus;
  bool enqueue(const CanFrame& frame);

  LoopbackCanBus* bus_ = nullptr;
  std::array<CanFrame, kQueueDepth> queue_{};
  std::size_t head_ = 0;
  std::size_t count_ = 0;
  TransportCounters counters_{};
};

class LoopbackCanBus {
 public:
  static constexpr std::size_t kMaxEndpoints = 4;
  LoopbackCanBus();
  LoopbackCanBus(const LoopbackCanBus&) = delete;
  LoopbackCanBus& operator=(const LoopbackCanBus&) = delete;

  LoopbackCanEndpoint& endpoint(std::size_t i) { return endpoints_[i]; }
  // Frame-level fault injection for tests: the next n frames sent on the bus are lost.
  void drop_next(std::size_t n) { drop_next_ = n; }

 private:
  friend class LoopbackCanEndpoint;
  TxStatus broadcast(const LoopbackCanEndpoint* from, const CanFrame& frame);
  std::array<LoopbackCanEndpoint, kMaxEndpoints> endpoints_{};
  std::size_t drop_next_ = 0;
};

}  // namespace fsw::io
