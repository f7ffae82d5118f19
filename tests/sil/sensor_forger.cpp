// sil-sensor-forger: a hostile local process on the SIL's LCM bus (tests/sil/forged_sensor.sh).
// It listens to the plant's sensor packets and, once it has seen the genuine packet of step
// TRIGGER (or a later one), takes what else is queued and publishes, ahead of the newest step seen (N), forged
// copies valid in every field but the step: one inside the step window (N + GAP) and a burst of
// BURST agreeing packets far ahead (N + 1000000 + i), each with a
// consistent t = step * dt. A freshness check that trusts the step would move its window and lock
// the real plant out. Prints how many packets it forged; bounded by --timeout.
//   sil-sensor-forger URL CHANNEL TRIGGER GAP BURST TIMEOUT_S
#include <lcm/lcm.h>
#include <poll.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstdint>

extern "C" {
#include "formation_sensor_t.h"
}

namespace {

struct Plan {
  long trigger = 0, gap = 0, burst = 0;
  const char* channel = nullptr;
  lcm_t* lcm = nullptr;
  int forged = 0;
  bool done = false;                  // the trigger step was seen
  formation_sensor_t template_packet{};
  std::int64_t newest = -1;           // the newest step seen on the bus
};

void forge(Plan* p, formation_sensor_t m, long step) {
  m.step = step;
  m.t = static_cast<double>(step) * m.dt;
  unsigned char buf[512];
  const int n = formation_sensor_t_encode(buf, 0, static_cast<int>(sizeof buf), &m);
  if (n > 0 && lcm_publish(p->lcm, p->channel, buf, static_cast<unsigned>(n)) == 0) ++p->forged;
}

void on_sensor(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* p = static_cast<Plan*>(user);
  formation_sensor_t m{};
  if (formation_sensor_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &m) < 0) return;
  if (m.step > p->newest) p->newest = m.step;
  if (p->done || m.step < p->trigger) return;
  p->done = true;
  p->template_packet = m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: sil-sensor-forger URL CHANNEL TRIGGER GAP BURST TIMEOUT_S\n");
    return 2;
  }
  Plan p;
  p.channel = argv[2];
  p.trigger = std::atol(argv[3]);
  p.gap = std::atol(argv[4]);
  p.burst = std::atol(argv[5]);
  const double timeout_s = std::atof(argv[6]);
  if (p.gap < 2 || p.burst < 0 || p.burst > 64 || !(timeout_s > 0.0 && timeout_s <= 600.0)) {
    std::fprintf(stderr, "sil-sensor-forger: GAP >= 2, BURST in [0, 64], TIMEOUT_S in (0, 600]\n");
    return 2;
  }
  p.lcm = lcm_create(argv[1]);
  if (p.lcm == nullptr) return 2;
  lcm_subscribe(p.lcm, p.channel, &on_sensor, &p);
  std::printf("ready\n");  // the launcher starts the plant after this line
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fd{lcm_get_fileno(p.lcm), POLLIN, 0};
  while (!p.done && std::chrono::steady_clock::now() < end) {
    if (poll(&fd, 1, 100) > 0) lcm_handle(p.lcm);
  }
  if (p.done) {
    // Ahead of the newest step seen (a loaded host may deliver the trigger late): the packets
    // claim steps the plant has not sent yet.
    while (lcm_handle_timeout(p.lcm, 0) > 0) {
    }
    formation_sensor_t m = p.template_packet;
    forge(&p, m, p.newest + p.gap);
    for (long i = 1; i <= p.burst; ++i) forge(&p, m, p.newest + 1000000 + i);
  }
  std::printf("forged=%d newest=%lld\n", p.forged, static_cast<long long>(p.newest));
  lcm_destroy(p.lcm);
  return p.done ? 0 : 1;
}
