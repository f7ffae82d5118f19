// libFuzzer target: the CAN decoders (fsw/interfaces/can/formation.dbc) and the command-set
// assembler on a sequence of frames.
// Input: 12-byte records (id lo, id hi, dlc, flags, 8 data bytes); flags bit 0 extended, 1 remote,
// 2 error, 3 "recompute the CRC" (so that the deeper paths are reached).
// The custom mutator starts from valid THR_CMD sets and heartbeats made by the encoder and
// changes signals: thrust raw values at and past the encodable maximum, Seq, Mode (defined and
// undefined codes), the identifier (neighbours of the DBC ids), DLC 0..15, flags, the CRC, and the
// order of frames (duplicates, drops, interleaved sets).
// Oracle: a decoded frame re-encodes to the same bytes; an assembled set is in range.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/can_codec.hpp"
#include "mutate.hpp"

namespace {

namespace bus = fsw::interfaces::can;
namespace io = fsw::io;
constexpr std::size_t kRecord = 12;
constexpr std::size_t kMaxRecords = 256;

void put(const io::CanFrame& f, bool fix_crc, std::uint8_t* r) {
  r[0] = static_cast<std::uint8_t>(f.id & 0xFFu);
  r[1] = static_cast<std::uint8_t>((f.id >> 8) & 0x7u);
  r[2] = f.dlc;
  r[3] = static_cast<std::uint8_t>((f.extended ? 1 : 0) | (f.remote ? 2 : 0) | (f.error ? 4 : 0) | (fix_crc ? 8 : 0));
  std::memcpy(r + 4, f.data.data(), 8);
}

io::CanFrame get(const std::uint8_t* r) {
  io::CanFrame f{};
  f.id = static_cast<std::uint32_t>(r[0] | (r[1] << 8)) & 0x7FFu;
  f.dlc = r[2];
  f.extended = (r[3] & 1) != 0;
  f.remote = (r[3] & 2) != 0;
  f.error = (r[3] & 4) != 0;
  std::memcpy(f.data.data(), r + 4, 8);
  if ((r[3] & 8) != 0) f.data[7] = io::frame_crc(f.id, f.data);
  return f;
}

// A valid six-frame THR_CMD set (thrusts anywhere in the encodable range), appended at *n.
void append_set(fuzz::Rng& r, std::uint8_t* data, std::size_t* n, std::size_t max_n) {
  io::ThrusterCommand c{};
  c.seq = static_cast<std::uint8_t>(r.below(bus::kSeqModulo));
  const fsw::interfaces::Mode modes[] = {fsw::interfaces::Mode::kStandby, fsw::interfaces::Mode::kKeep,
                                         fsw::interfaces::Mode::kReconfig, fsw::interfaces::Mode::kSafe};
  c.mode = modes[r.below(4)];
  for (double& t : c.thrust_n) t = r.chance(3) ? 0.0 : r.uniform() * bus::kThrustMaxEncodableN;
  std::array<io::CanFrame, bus::kThrCmdFrames> frames{};
  if (io::encode_thruster_command(c, &frames) != io::CodecStatus::kOk) std::abort();
  for (const auto& f : frames) {
    if (*n < max_n) put(f, false, data + (*n)++ * kRecord);
  }
  if (r.chance(2) && *n < max_n) {
    io::Heartbeat hb{};
    hb.cycle = static_cast<std::uint32_t>(r.next());
    hb.mode = c.mode;
    hb.fault_count = static_cast<std::uint8_t>(r.next());
    hb.seq = c.seq;
    io::CanFrame g{};
    if (io::encode_heartbeat(hb, &g) == io::CodecStatus::kOk) put(g, false, data + (*n)++ * kRecord);
  }
}

// One signal or header change of frame f, aimed at a check of the decoder or the assembler.
void mutate_frame(fuzz::Rng& r, io::CanFrame* f, bool* fix_crc) {
  *fix_crc = !r.chance(8);
  switch (r.below(7)) {
    case 0: {  // a thrust signal (3 bytes little-endian) at or past the encodable maximum
      const std::uint32_t v[] = {0u, 1u, bus::kThrustRawMax - 1u, bus::kThrustRawMax, bus::kThrustRawMax + 1u,
                                 static_cast<std::uint32_t>(r.next())};
      const std::uint32_t raw = v[r.below(6)] & 0xFFFFFFu;
      const std::size_t at = r.chance(2) ? 0 : 3;
      for (std::size_t k = 0; k < 3; ++k) f->data[at + k] = static_cast<std::uint8_t>(raw >> (8 * k));
      break;
    }
    case 1:  // Seq (low nibble of byte 6) or Mode (high nibble): defined and undefined codes
      f->data[6] = static_cast<std::uint8_t>(r.chance(2) ? (f->data[6] & 0xF0u) | r.below(16)
                                                         : (f->data[6] & 0x0Fu) | (r.below(16) << 4));
      break;
    case 2: {  // identifier: the DBC ids and their neighbours
      const std::uint32_t ids[] = {bus::kHeartbeatId, bus::kThrCmdBaseId, bus::kThrCmdBaseId + bus::kThrCmdFrames - 1,
                                   bus::kThrCmdBaseId + bus::kThrCmdFrames, bus::kThrCmdBaseId - 1,
                                   bus::kHeartbeatId + 1, 0x7FFu, 0u};
      f->id = ids[r.below(8)] + (r.chance(2) ? static_cast<std::uint32_t>(r.below(bus::kThrCmdFrames)) : 0u);
      f->id &= 0x7FFu;
      break;
    }
    case 3:
      f->dlc = static_cast<std::uint8_t>(r.chance(2) ? bus::kFrameLength - 1 + r.below(3) : r.below(16));
      break;
    case 4:
      f->extended = r.chance(2);
      f->remote = r.chance(3);
      f->error = r.chance(3);
      break;
    case 5:  // any data byte
      f->data[r.below(8)] = static_cast<std::uint8_t>(r.next());
      break;
    default:  // the CRC left wrong by one bit
      *fix_crc = false;
      f->data[7] = static_cast<std::uint8_t>(io::frame_crc(f->id, f->data) ^ (1u << r.below(8)));
      break;
  }
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  fuzz::Rng r(seed);
  const std::size_t max_n = max_size / kRecord < kMaxRecords ? max_size / kRecord : kMaxRecords;
  std::size_t n = size / kRecord;
  if (n == 0 || r.chance(64)) {
    n = 0;
    for (std::size_t k = 1 + r.below(3); k > 0; --k) append_set(r, data, &n, max_n);
    return n * kRecord;
  }
  const std::size_t i = r.below(n);
  std::uint8_t* rec = data + i * kRecord;
  switch (r.below(6)) {
    case 0:
    case 1:
    case 2: {
      io::CanFrame f = get(rec);
      bool fix = true;
      mutate_frame(r, &f, &fix);
      put(f, fix, rec);
      break;
    }
    case 3:
      append_set(r, data, &n, max_n);
      break;
    case 4:  // duplicate, drop or swap frames (sets interleaved, frames lost)
      if (r.chance(3) && n < max_n) {
        std::memcpy(data + n++ * kRecord, rec, kRecord);
      } else if (r.chance(2) && n > 1) {
        std::memmove(rec, rec + kRecord, (n - i - 1) * kRecord);
        --n;
      } else {
        std::uint8_t tmp[kRecord];
        std::uint8_t* other = data + r.below(n) * kRecord;
        std::memcpy(tmp, rec, kRecord);
        std::memcpy(rec, other, kRecord);
        std::memcpy(other, tmp, kRecord);
      }
      break;
    default:
      (void)LLVMFuzzerMutate(rec, kRecord, kRecord);
      break;
  }
  return n * kRecord;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fsw::io::ThrusterCommandAssembler assembler;
  for (std::size_t off = 0; off + kRecord <= size && off < kMaxRecords * kRecord; off += kRecord) {
    const fsw::io::CanFrame f = get(data + off);
    fsw::io::ThrusterFrame tf{};
    if (fsw::io::decode_thruster_frame(f, &tf) == fsw::io::CodecStatus::kOk) {
      if (tf.index >= fsw::interfaces::can::kThrCmdFrames || tf.seq >= 16) std::abort();
      // Re-encoding the decoded values must give the same bytes back.
      fsw::io::ThrusterCommand c{};
      c.seq = tf.seq;
      c.mode = tf.mode;
      c.thrust_n[2u * tf.index] = fsw::io::raw_to_thrust(tf.raw[0]);
      c.thrust_n[2u * tf.index + 1u] = fsw::io::raw_to_thrust(tf.raw[1]);
      std::array<fsw::io::CanFrame, fsw::interfaces::can::kThrCmdFrames> frames{};
      if (fsw::io::encode_thruster_command(c, &frames) != fsw::io::CodecStatus::kOk) std::abort();
      if (frames[tf.index].data != f.data) std::abort();
    }
    fsw::io::Heartbeat hb{};
    if (fsw::io::decode_heartbeat(f, &hb) == fsw::io::CodecStatus::kOk) {
      fsw::io::CanFrame g{};
      if (fsw::io::encode_heartbeat(hb, &g) != fsw::io::CodecStatus::kOk || g.data != f.data) std::abort();
    }
    if (assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete) {
      for (double t : assembler.command().thrust_n) {
        if (!(t >= 0.0 && t <= fsw::interfaces::can::kThrustMaxEncodableN)) std::abort();
      }
    }
  }
  return 0;
}
