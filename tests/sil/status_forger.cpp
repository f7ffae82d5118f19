// sil-status-forger: a hostile local process on the SIL's LCM buses (tests/sil/forged_status.sh).
// It follows the plant's sensor packets (the step k the lockstep is on) and the fsw's statuses,
// and for every packet of steps FIRST .. FIRST + COUNT - 1 publishes on the status channel
//   * one status for the step the lockstep waits for (k - 1) with one field broken (NaN, Inf,
//     a mode or GNC status code out of range, a negative counter or cycle time, t != step dt),
//   * one far ahead (k + 10^6) and one far behind (k - 10^6),
//   * FLOOD more, alternately far ahead and far behind (k +- (10^6 + i)),
// and, for each of the fsw's own statuses of those steps, one copy right after it whose figures
// it forged (mode SAFE, a 3000 s cycle time, counters 999999): a duplicate of an answered step.
// None of them is for the step the lockstep waits for and not yet answered, so a plant that
// takes at most one valid status per step, only for the steps it waits for, refuses them all.
// Paced by the plant: one burst for the newest packet only (packets it fell behind on are
// skipped), so that at most FLOOD + 3 forged statuses and a copy per fsw status arrive per step
// and the plant's socket buffer (some hundred datagrams) never overflows: what is measured is
// the plant's refusal, not the kernel's.
// Each forged status carries rx_errors = kMark, by which the forger skips its own copies.
// Prints its counts per kind; bounded by TIMEOUT_S.
//   sil-status-forger SENSOR_URL FSW_URL SENSOR_CHANNEL STATUS_CHANNEL FIRST COUNT FLOOD TIMEOUT_S
#include <lcm/lcm.h>
#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

extern "C" {
#include "formation_fsw_status_t.h"
#include "formation_sensor_t.h"
}

namespace {

constexpr std::int32_t kMark = 0x46524745;  // 'FRGE'
constexpr long kFar = 1000000;
constexpr int kBrokenKinds = 8;

struct Forger {
  lcm_t* sensor_lcm = nullptr;
  lcm_t* fsw_lcm = nullptr;
  const char* status_channel = nullptr;
  long first = 0, count = 0, flood = 0;
  formation_fsw_status_t last_real{};  // template: the fsw's latest status
  long invalid = 0, ahead = 0, behind = 0, duplicate = 0;
  long last_packet = -1;
  double dt = 0.0;
  bool new_packet = false;
  bool done = false;
};

bool in_window(const Forger& f, long step) { return step >= f.first && step < f.first + f.count; }

bool publish(Forger* f, formation_fsw_status_t st) {
  st.rx_errors = kMark;
  unsigned char buf[512];
  const int n = formation_fsw_status_t_encode(buf, 0, static_cast<int>(sizeof buf), &st);
  return n > 0 && lcm_publish(f->fsw_lcm, f->status_channel, buf, static_cast<unsigned>(n)) == 0;
}

formation_fsw_status_t for_step(const Forger& f, long step, double dt) {
  formation_fsw_status_t st = f.last_real;
  st.step = step;
  st.t = static_cast<double>(step) * dt;
  return st;
}

// One field out of its range, by kind (each would pass every other check).
formation_fsw_status_t broken(formation_fsw_status_t st, long kind) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  switch (kind % kBrokenKinds) {
    case 0: st.e1 = kNaN; break;
    case 1: st.force_eci[1] = std::numeric_limits<double>::infinity(); break;
    case 2: st.mode = 9; break;
    case 3: st.gnc_status = -1; break;
    case 4: st.sensor_accepted = -5; break;
    case 5: st.compute_ns = -1; break;
    case 6: st.t += 0.5; break;
    default: st.t = kNaN; break;
  }
  return st;
}

void on_sensor(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* f = static_cast<Forger*>(user);
  formation_sensor_t m{};
  if (formation_sensor_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &m) < 0) return;
  f->new_packet = f->new_packet || static_cast<long>(m.step) != f->last_packet;
  f->last_packet = static_cast<long>(m.step);
  f->dt = m.dt;
  // Two packets past the window: the fsw's status of its last step has come (and been copied).
  f->done = f->done || f->last_packet >= f->first + f->count + 2;
}

// The burst for the newest packet k.
void forge_burst(Forger* f) {
  const long k = f->last_packet;
  f->new_packet = false;
  if (!in_window(*f, k)) return;
  f->invalid += publish(f, broken(for_step(*f, k - 1, f->dt), k)) ? 1 : 0;
  f->ahead += publish(f, for_step(*f, k + kFar, f->dt)) ? 1 : 0;
  f->behind += publish(f, for_step(*f, k - kFar, f->dt)) ? 1 : 0;
  for (long i = 1; i <= f->flood; ++i) {
    if (i % 2 == 1) {
      f->ahead += publish(f, for_step(*f, k + kFar + i, f->dt)) ? 1 : 0;
    } else {
      f->behind += publish(f, for_step(*f, k - kFar - i, f->dt)) ? 1 : 0;
    }
  }
}

// Handles what is queued on one LCM instance, bounded.
void handle_pending(lcm_t* lcm) {
  pollfd fd{lcm_get_fileno(lcm), POLLIN, 0};
  for (int i = 0; i < 10000 && poll(&fd, 1, 0) > 0; ++i) lcm_handle(lcm);
}

void on_status(const lcm_recv_buf_t* rbuf, const char*, void* user) {
  auto* f = static_cast<Forger*>(user);
  formation_fsw_status_t st{};
  if (formation_fsw_status_t_decode(rbuf->data, 0, static_cast<int>(rbuf->data_size), &st) < 0 ||
      st.rx_errors == kMark) {
    return;  // not decodable, or one of ours
  }
  f->last_real = st;
  if (!in_window(*f, static_cast<long>(st.step))) return;
  st.mode = 4;  // SAFE
  st.compute_ns = 3000000000000LL;
  st.sensor_accepted = st.sensor_rejected = st.gnc_failures = st.saturations = 999999;
  st.e1 = st.e2 = 12345.0;
  f->duplicate += publish(f, st) ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 9) {
    std::fprintf(stderr,
                 "usage: sil-status-forger SENSOR_URL FSW_URL SENSOR_CHANNEL STATUS_CHANNEL FIRST COUNT FLOOD TIMEOUT_S\n");
    return 2;
  }
  Forger f;
  f.status_channel = argv[4];
  f.first = std::atol(argv[5]);
  f.count = std::atol(argv[6]);
  f.flood = std::atol(argv[7]);
  const double timeout_s = std::atof(argv[8]);
  if (f.first < 1 || f.count < 1 || f.count > 100000 || f.flood < 0 || f.flood > 200 ||
      !(timeout_s > 0.0 && timeout_s <= 600.0)) {
    std::fprintf(stderr, "sil-status-forger: FIRST >= 1, COUNT in [1, 1e5], FLOOD in [0, 200], TIMEOUT_S in (0, 600]\n");
    return 2;
  }
  f.sensor_lcm = lcm_create(argv[1]);
  f.fsw_lcm = lcm_create(argv[2]);
  if (f.sensor_lcm == nullptr || f.fsw_lcm == nullptr) return 2;
  lcm_subscription_t* s1 = lcm_subscribe(f.sensor_lcm, argv[3], &on_sensor, &f);
  lcm_subscription_t* s2 = lcm_subscribe(f.fsw_lcm, argv[4], &on_status, &f);
  // Our own copies come back on the status channel: room for them, so that none of the fsw's is lost.
  if (s1 == nullptr || s2 == nullptr || lcm_subscription_set_queue_capacity(s1, 4096) != 0 ||
      lcm_subscription_set_queue_capacity(s2, 4096) != 0) {
    return 2;
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{lcm_get_fileno(f.sensor_lcm), POLLIN, 0}, {lcm_get_fileno(f.fsw_lcm), POLLIN, 0}};
  while (!f.done && std::chrono::steady_clock::now() < end) {
    if (poll(fds, 2, 100) <= 0) continue;
    // The fsw's statuses first: a duplicate follows its original as closely as we can.
    if ((fds[1].revents & POLLIN) != 0) handle_pending(f.fsw_lcm);
    if ((fds[0].revents & POLLIN) != 0) handle_pending(f.sensor_lcm);
    if (f.new_packet) forge_burst(&f);
  }
  std::printf("forged=%ld invalid=%ld ahead=%ld behind=%ld duplicate=%ld last_packet=%ld\n",
              f.invalid + f.ahead + f.behind + f.duplicate, f.invalid, f.ahead, f.behind, f.duplicate, f.last_packet);
  lcm_destroy(f.sensor_lcm);
  lcm_destroy(f.fsw_lcm);
  return f.done ? 0 : 1;
}
