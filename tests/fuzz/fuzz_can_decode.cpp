// libFuzzer target: the CAN decoders and the command-set assembler on arbitrary frames.
// Input: a sequence of 12-byte records (id lo, id hi, dlc, flags, 8 data bytes).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "io/can_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fsw::io::ThrusterCommandAssembler assembler;
  for (std::size_t off = 0; off + 12 <= size; off += 12) {
    const std::uint8_t* r = data + off;
    fsw::io::CanFrame f{};
    f.id = static_cast<std::uint32_t>(r[0] | (r[1] << 8)) & 0x7FFu;
    f.dlc = r[2];
    f.extended = (r[3] & 1) != 0;
    f.remote = (r[3] & 2) != 0;
    f.error = (r[3] & 4) != 0;
    std::memcpy(f.data.data(), r + 4, 8);
    if ((r[3] & 8) != 0) {  // often make the CRC right, so that the deeper paths are reached
      f.data[7] = fsw::io::frame_crc(f.id, f.data);
    }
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
