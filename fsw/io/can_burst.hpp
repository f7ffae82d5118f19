// The CAN-over-LCM burst (interfaces/lcm/can_burst_t.lcm): one control tick's classic CAN
// frames in one LCM message. Packing and the receive-side checks are here, apart from the
// transport, so that they are testable without a bus. The frames themselves (id, DLC, bytes)
// are exactly those on the wire; the DBC encoding is the codec's (io/can_codec.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "io/can_frame.hpp"

extern "C" {
#include "formation_can_burst_t.h"
}

namespace fsw::io {

inline constexpr std::size_t kMaxBurstFrames = FORMATION_CAN_BURST_T_MAX_FRAMES;
static_assert(kMaxBurstFrames == sizeof(formation_can_burst_t::id) / sizeof(formation_can_burst_t::id[0]),
              "MAX_FRAMES and the array sizes of can_burst_t must agree");

// What the LCM bus carries: classic 11-bit data frames, DLC 0..8 (no extended, remote or error
// frames).
bool burst_frame_is_sendable(const CanFrame& f);

// Fills *m with frames (1..kMaxBurstFrames of them, every one burst_frame_is_sendable), the
// unused slots zero. False, *m untouched, otherwise.
bool pack_burst(std::span<const CanFrame> frames, std::int64_t utime, std::int32_t source, formation_can_burst_t* m);

// The burst's frame count, or 0 if it is out of range (the burst is then discarded whole).
std::size_t burst_count(const formation_can_burst_t& m);

// Frame i (< burst_count(m)) of a received burst; false if its id or DLC is out of range.
bool unpack_burst_frame(const formation_can_burst_t& m, std::size_t i, CanFrame* out);

}  // namespace fsw::io
