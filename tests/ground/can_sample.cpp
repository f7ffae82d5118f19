// ground-can-sample: puts a known sequence of follower-bus frames, encoded with the project's
// codec, either on stdout in candump's log format (for the documented
// `candump vcan0 | python3 -m cantools decode formation.dbc` pipeline) or on the bus carried
// over LCM (for can-monitor --can lcm). The sequence: heartbeats 0..2, command sets with Seq
// 0, 1, 2, 5 (3 and 4 missing), then a set whose first frame has a corrupted checksum. On LCM
// (--channel: whose bus) each set goes as one burst, a heartbeat alone; --forge then adds two
// hostile bursts: one whose frame count is out of range, and heartbeat 3 with a frame of DLC 12.
#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstdio>
#include <span>
#include <thread>
#include <vector>

#include "io/can_codec.hpp"
#include "io/lcm_bus.hpp"
#include "io/lcm_can_transport.hpp"

namespace bus = fsw::interfaces::can;
using fsw::io::CanFrame;

namespace {
std::vector<CanFrame> sequence() {
  std::vector<CanFrame> out;
  for (std::uint8_t i = 0; i < 3; ++i) {
    fsw::io::Heartbeat hb{};
    hb.cycle = 10u * i;
    hb.mode = fsw::interfaces::Mode::kKeep;
    hb.seq = i;
    CanFrame f{};
    fsw::io::encode_heartbeat(hb, &f);
    out.push_back(f);
  }
  const std::uint8_t seqs[] = {0, 1, 2, 5, 6};
  for (std::size_t k = 0; k < sizeof seqs; ++k) {
    fsw::io::ThrusterCommand c{};
    c.seq = seqs[k];
    c.mode = fsw::interfaces::Mode::kKeep;
    for (std::size_t i = 0; i < bus::kNumThrusters; ++i) c.thrust_n[i] = 1e-3 * static_cast<double>(i % 4);
    std::array<CanFrame, bus::kThrCmdFrames> f{};
    fsw::io::encode_thruster_command(c, &f);
    if (k == 4) f[0].data[1] ^= 0x40;  // corrupt: bad CRC
    out.insert(out.end(), f.begin(), f.end());
  }
  return out;
}

// Raw LCM messages, past the transport's send-side checks.
void forge_bursts(fsw::io::LcmBus& lcm, const char* channel) {
  fsw::io::Heartbeat hb{};
  hb.cycle = 30;
  hb.mode = fsw::interfaces::Mode::kKeep;
  hb.seq = 3;
  std::array<CanFrame, 2> f{};
  fsw::io::encode_heartbeat(hb, &f[0]);
  f[1] = f[0];
  formation_can_burst_t m{};
  fsw::io::pack_burst(f, 0, 1, &m);
  m.dlc[1] = 12;  // the heartbeat passes, this frame is dropped
  formation_can_burst_t over = m;
  over.count = 9;  // discarded whole
  for (const formation_can_burst_t* b : {&over, &m}) {
    std::array<std::uint8_t, 256> buf{};
    const int n = formation_can_burst_t_encode(buf.data(), 0, static_cast<int>(buf.size()), b);
    lcm_publish(lcm.handle(), channel, buf.data(), static_cast<unsigned>(n));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ground-can-sample: known follower-bus frames for the CAN inspection tests"};
  std::string to = "candump";
  std::string lcm_url = fsw::io::kDefaultLcmUrl;
  double delay = 0.5;
  app.add_option("--to", to, "candump (stdout) or lcm")->check(CLI::IsMember({"candump", "lcm"}));
  app.add_option("--lcm-url", lcm_url, "LCM URL");
  app.add_option("--delay", delay, "seconds to wait before sending on LCM (subscriber start-up)");
  std::string channel = "CAN0";
  bool forge = false;
  app.add_option("--channel", channel, "LCM channel of the bus (CAN0: follower 1, CAN_K: follower K)");
  app.add_flag("--forge", forge, "after the sequence, two hostile bursts (LCM only)");
  CLI11_PARSE(app, argc, argv);
  const auto frames = sequence();
  if (to == "candump") {
    for (const auto& f : frames) {
      std::printf("  vcan0  %03X   [%u] ", f.id, f.dlc);
      for (int i = 0; i < f.dlc; ++i) std::printf(" %02X", f.data[static_cast<std::size_t>(i)]);
      std::printf("\n");
    }
    return 0;
  }
  fsw::io::LcmBus lcm;
  if (!lcm.open(lcm_url.c_str())) {
    std::fprintf(stderr, "ground-can-sample: cannot open LCM %s\n", lcm_url.c_str());
    return 2;
  }
  fsw::io::LcmCanTransport t(&lcm, channel.c_str(), 1);
  if (!t.start(false)) return 2;
  std::this_thread::sleep_for(std::chrono::duration<double>(delay));
  // As the fsw sends them: a heartbeat on its own, each command set as one burst.
  for (std::size_t i = 0; i < frames.size();) {
    const std::size_t n = frames[i].id == bus::kHeartbeatId ? 1 : bus::kThrCmdFrames;
    if (t.send_burst(std::span<const CanFrame>(frames).subspan(i, n)) != n) {
      std::fprintf(stderr, "ground-can-sample: send failed\n");
      return 1;
    }
    i += n;
    lcm.poll(0);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (forge) forge_bursts(lcm, channel.c_str());
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return 0;
}
