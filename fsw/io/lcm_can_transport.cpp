#include "io/lcm_can_transport.hpp"

#include <cstring>
#include <ctime>

namespace fsw::io {
namespace {

std::int64_t monotonic_us() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

}  // namespace

LcmCanTransport::LcmCanTransport(LcmBus* bus, const char* channel, std::int32_t node_id)
    : bus_(bus), channel_(channel), node_id_(node_id), outbox_(bus, channel, &formation_can_frame_t_encode) {}

bool LcmCanTransport::start(bool receive) {
  if (!receive) {
    return bus_ != nullptr && bus_->is_open();
  }
  return inbox_.subscribe(bus_, channel_, &formation_can_frame_t_decode,
                          &formation_can_frame_t_encoded_size);
}

TxStatus LcmCanTransport::send(const CanFrame& frame) {
  if (!frame_is_sendable(frame) || frame.extended || frame.remote) {
    ++counters_.tx_invalid;  // the LCM bus carries classic 11-bit data frames only
    return TxStatus::kInvalidFrame;
  }
  formation_can_frame_t m{};
  m.utime = monotonic_us();
  m.source = node_id_;
  m.id = static_cast<std::int32_t>(frame.id);
  m.dlc = static_cast<std::int8_t>(frame.dlc);
  std::memcpy(m.data, frame.data.data(), sizeof(m.data));
  if (!outbox_.publish(m)) {
    ++counters_.tx_error;
    return TxStatus::kError;
  }
  ++counters_.tx_ok;
  return TxStatus::kOk;
}

RxStatus LcmCanTransport::receive(CanFrame* frame, std::int64_t timeout_us) {
  formation_can_frame_t m{};
  bool polled = false;
  // Bounded: the bus is serviced at most once per call and at most kQueueDepth + 1 queued
  // frames are examined (own frames are skipped).
  for (std::size_t attempt = 0; attempt <= kQueueDepth; ++attempt) {
    if (!inbox_.pop(&m)) {
      if (polled) {
        return RxStatus::kTimeout;
      }
      polled = true;
      if (bus_->poll(timeout_us) < 0) {
        ++counters_.rx_error;
        return RxStatus::kError;
      }
      if (!inbox_.pop(&m)) {
        return RxStatus::kTimeout;
      }
    }
    if (m.source == node_id_) {
      continue;
    }
    if (m.dlc < 0 || m.dlc > 8 || m.id < 0 || m.id > 0x7FF) {
      ++counters_.rx_dropped;
      return RxStatus::kDropped;
    }
    CanFrame f{};
    f.id = static_cast<std::uint32_t>(m.id);
    f.dlc = static_cast<std::uint8_t>(m.dlc);
    std::memcpy(f.data.data(), m.data, sizeof(m.data));
    *frame = f;
    ++counters_.rx_ok;
    return RxStatus::kFrame;
  }
  return RxStatus::kTimeout;
}

}  // namespace fsw::io
