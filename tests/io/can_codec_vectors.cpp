// Prints THR_CMD and FSW_HEARTBEAT frames encoded by the flight codec, one JSON object per line,
// for check_dbc.py to decode independently with cantools.
#include <cstdio>

#include "io/can_codec.hpp"

int main() {
  namespace bus = fsw::interfaces::can;
  unsigned state = 12345u;
  auto next = [&state]() {
    state = state * 1103515245u + 12345u;
    return (state >> 8) & 0xFFFFFFu;
  };
  for (int n = 0; n < 50; ++n) {
    fsw::io::ThrusterCommand c{};
    for (auto& t : c.thrust_n) {
      t = fsw::io::raw_to_thrust(next());
    }
    c.seq = static_cast<std::uint8_t>((n * 7) % 16);
    c.mode = static_cast<fsw::interfaces::Mode>(n % 5);
    std::array<fsw::io::CanFrame, bus::kThrCmdFrames> frames{};
    if (fsw::io::encode_thruster_command(c, &frames) != fsw::io::CodecStatus::kOk) {
      return 1;
    }
    for (std::size_t k = 0; k < frames.size(); ++k) {
      std::printf("{\"id\": %u, \"data\": \"", frames[k].id);
      for (auto b : frames[k].data) {
        std::printf("%02x", b);
      }
      std::printf("\", \"ThrustA\": %.12e, \"ThrustB\": %.12e, \"Seq\": %u, \"Mode\": %u}\n",
                  c.thrust_n[2 * k], c.thrust_n[2 * k + 1], c.seq, static_cast<unsigned>(c.mode));
    }
  }
  fsw::io::Heartbeat hb{0xDEADBEEFu, fsw::interfaces::Mode::kSafe, 3, 9};
  fsw::io::CanFrame f{};
  if (fsw::io::encode_heartbeat(hb, &f) != fsw::io::CodecStatus::kOk) {
    return 1;
  }
  std::printf("{\"id\": %u, \"data\": \"", f.id);
  for (auto b : f.data) {
    std::printf("%02x", b);
  }
  std::printf("\", \"Cycle\": %u, \"Mode\": 4, \"FaultCount\": 3, \"Seq\": 9}\n", hb.cycle);
  return 0;
}
