#include "io/loopback_can.hpp"

namespace fsw::io {

LoopbackCanBus::LoopbackCanBus() {
  for (auto& e : endpoints_) {
    e.bus_ = this;
  }
}

TxStatus LoopbackCanBus::broadcast(const LoopbackCanEndpoint* from, const CanFrame& frame) {
  if (drop_next_ > 0) {
    --drop_next_;
    return TxStatus::kOk;  // lost on the wire: the sender cannot tell
  }
  for (auto& e : endpoints_) {
    if (&e != from) {
      (void)e.enqueue(frame);
    }
  }
  return TxStatus::kOk;
}

bool LoopbackCanEndpoint::enqueue(const CanFrame& frame) {
  if (count_ >= kQueueDepth) {
    ++counters_.rx_dropped;
    return false;
  }
  queue_[(head_ + count_) % kQueueDepth] = frame;
  ++count_;
  return true;
}

TxStatus LoopbackCanEndpoint::send(const CanFrame& frame) {
  if (!frame_is_sendable(frame)) {
    ++counters_.tx_invalid;
    return TxStatus::kInvalidFrame;
  }
  const TxStatus s = bus_->broadcast(this, frame);
  if (s == TxStatus::kOk) {
    ++counters_.tx_ok;
  }
  return s;
}

RxStatus LoopbackCanEndpoint::receive(CanFrame* frame, std::int64_t /*timeout_us*/) {
  if (count_ == 0) {
    return RxStatus::kTimeout;
  }
  *frame = queue_[head_];
  head_ = (head_ + 1) % kQueueDepth;
  --count_;
  ++counters_.rx_ok;
  return RxStatus::kFrame;
}

}  // namespace fsw::io
