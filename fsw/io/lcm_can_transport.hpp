// The follower's CAN bus carried over LCM (channel "CAN0" by default), for hosts whose kernel
// has no SocketCAN. Frames keep their CAN identity (id, DLC, 8 bytes) and are validated on both
// ends exactly like SocketCAN frames; a node drops frames it sent itself.
#pragma once

#include <cstdint>

#include "io/can_transport.hpp"
#include "io/lcm_bus.hpp"

extern "C" {
#include "formation_can_frame_t.h"
}

namespace fsw::io {

class LcmCanTransport final : public CanTransport {
 public:
  static constexpr std::size_t kQueueDepth = 64;

  // node_id identifies this endpoint on the bus (any value unique among the bus's nodes).
  LcmCanTransport(LcmBus* bus, const char* channel, std::int32_t node_id);
  // Call once during initialisation. receive = false: transmit-only node (no subscription, so
  // the node's own traffic never wakes its LCM loop).
  bool start(bool receive = true);

  TxStatus send(const CanFrame& frame) override;
  // Returns a queued frame at once, otherwise services the LCM bus for up to timeout_us.
  RxStatus receive(CanFrame* frame, std::int64_t timeout_us) override;
  const TransportCounters& counters() const override { return counters_; }
  const InboxCounters& inbox_counters() const { return inbox_.counters(); }

 private:
  LcmBus* bus_;
  const char* channel_;
  std::int32_t node_id_;
  LcmInbox<formation_can_frame_t, kQueueDepth> inbox_;
  LcmOutbox<formation_can_frame_t, 64> outbox_;
  TransportCounters counters_{};
};

}  // namespace fsw::io
