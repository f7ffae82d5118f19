#include "io/can_burst.hpp"

#include <cstring>

#include "io/can_transport.hpp"

namespace fsw::io {

bool burst_frame_is_sendable(const CanFrame& f) { return frame_is_sendable(f) && !f.extended && !f.remote; }

bool pack_burst(std::span<const CanFrame> frames, std::int64_t utime, std::int32_t source, formation_can_burst_t* m) {
  if (frames.empty() || frames.size() > kMaxBurstFrames) {
    return false;
  }
  for (const CanFrame& f : frames) {
    if (!burst_frame_is_sendable(f)) {
      return false;
    }
  }
  formation_can_burst_t b{};
  b.utime = utime;
  b.source = source;
  b.count = static_cast<std::int8_t>(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    b.id[i] = static_cast<std::int32_t>(frames[i].id);
    b.dlc[i] = static_cast<std::int8_t>(frames[i].dlc);
    std::memcpy(b.data[i], frames[i].data.data(), sizeof(b.data[i]));
  }
  *m = b;
  return true;
}

std::size_t burst_count(const formation_can_burst_t& m) {
  if (m.count < 1 || static_cast<std::size_t>(m.count) > kMaxBurstFrames) {
    return 0;
  }
  return static_cast<std::size_t>(m.count);
}

bool unpack_burst_frame(const formation_can_burst_t& m, std::size_t i, CanFrame* out) {
  if (i >= kMaxBurstFrames || m.dlc[i] < 0 || m.dlc[i] > 8 || m.id[i] < 0 || m.id[i] > 0x7FF) {
    return false;
  }
  CanFrame f{};
  f.id = static_cast<std::uint32_t>(m.id[i]);
  f.dlc = static_cast<std::uint8_t>(m.dlc[i]);
  std::memcpy(f.data.data(), m.data[i], sizeof(m.data[i]));
  *out = f;
  return true;
}

}  // namespace fsw::io
