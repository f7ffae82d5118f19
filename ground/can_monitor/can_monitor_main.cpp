// can-monitor: decodes the follower bus live (SocketCAN interface, or the bus carried over LCM
// on hosts without CAN), printing command sets and heartbeats and flagging bad checksums and
// sequence gaps. Exit status 1 if any problem was seen (for scripts).
#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>

#include "can_monitor/can_monitor.hpp"
#include "io/lcm_bus.hpp"
#include "io/lcm_can_transport.hpp"
#include "io/socketcan_transport.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"can-monitor: live decoder of the follower CAN bus (formation.dbc)"};
  std::string can = "vcan0";
  std::string lcm_url = fsw::io::kDefaultLcmUrl;
  std::string channel = "CAN0";
  double duration = 0.0;
  bool quiet = false;
  app.add_option("--can", can, "SocketCAN interface (e.g. vcan0), or 'lcm' for the bus carried over LCM");
  app.add_option("--lcm-url", lcm_url, "LCM URL when --can lcm (ttl=0 udpm or memq)");
  app.add_option("--channel", channel, "LCM channel of the bus when --can lcm");
  app.add_option("--duration", duration, "stop after this many seconds (0: until SIGINT)");
  app.add_flag("-q,--quiet", quiet, "print only problems and the final summary");
  CLI11_PARSE(app, argc, argv);

  fsw::io::LcmBus bus;
  std::unique_ptr<fsw::io::CanTransport> t;
  if (can == "lcm") {
    if (!bus.open(lcm_url.c_str())) {
      std::fprintf(stderr, "can-monitor: cannot open LCM '%s'\n", lcm_url.c_str());
      return 2;
    }
    auto l = std::make_unique<fsw::io::LcmCanTransport>(&bus, channel.c_str(), 0x7EAD);
    if (!l->start(true)) {
      std::fprintf(stderr, "can-monitor: cannot subscribe '%s'\n", channel.c_str());
      return 2;
    }
    t = std::move(l);
  } else {
    auto s = std::make_unique<fsw::io::SocketCanTransport>();
    const auto st = s->open(can.c_str());
    if (st != fsw::io::OpenStatus::kOk) {
      std::fprintf(stderr, "can-monitor: cannot open '%s': %s (use --can lcm on kernels without CAN)\n", can.c_str(),
                   fsw::io::to_string(st));
      return 3;
    }
    t = std::move(s);
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  ground::CanMonitor mon;
  const auto start = std::chrono::steady_clock::now();
  while (g_stop == 0) {
    if (duration > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration) break;
    fsw::io::CanFrame f{};
    if (t->receive(&f, 100000) != fsw::io::RxStatus::kFrame) continue;
    const std::string line = mon.on_frame(f);
    const bool problem = line.find("BAD-CRC") != std::string::npos || line.find("GAP") != std::string::npos ||
                         line.find("MALFORMED") != std::string::npos || line.find("INCOMPLETE") != std::string::npos;
    if (!line.empty() && (!quiet || problem)) std::printf("%s\n", line.c_str());
  }
  std::printf("SUMMARY %s\n", mon.summary().c_str());
  const auto& c = mon.counters();
  return (c.bad_crc + c.seq_gaps + c.malformed + c.sets_incomplete + c.heartbeat_gaps) > 0 ? 1 : 0;
}
