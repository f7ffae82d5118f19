// libFuzzer target: a stream of LCM sensor packets (formation_sensor_t, 196 bytes each) through
// lcm-gen decoding, the flight software's validation (io::validate_sensor) and the GNC cycle's
// stateful step window (GncCycle::offer_sensor: stale steps, step jumps, re-synchronisation,
// stale ticks), the way the executive feeds it, on the tick clock (tick * base period).
//
// Input: records of 1 control byte + one encoded packet (kRecord bytes). Control byte bits 0-1:
// control ticks run after the packet (0..3), which is also how time passes between packets. The custom mutator decodes the records, changes
// fields (step, t, dt, NaN/Inf/huge values, quaternion norm, radius, speed, separation, flags),
// inserts plausible next packets or runs of step-jump packets, and re-encodes; an input that
// does not decode becomes a fresh valid sequence, so the campaign needs no committed seeds.
//
// Oracle: what is accepted is finite, passes validation on its own, has a step after the last
// accepted one, and is the next step (last + 1), or, only after a base period without an
// accepted packet, a step inside the window (last, last + max_step_gap] or the
// resync_packets-th of consecutive agreeing jump packets; a jump while live is refused as such;
// every packet is counted exactly once.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "executive/gnc_cycle.hpp"
#include "io/message_validation.hpp"
#include "mutate.hpp"

extern "C" {
#include "formation_sensor_t.h"
}

namespace {

namespace ex = fsw::executive;
namespace io = fsw::io;

constexpr std::size_t kPacket = 196;  // formation_sensor_t_encoded_size (checked below)
constexpr std::size_t kRecord = 1 + kPacket;
constexpr std::size_t kMaxRecords = 64;

void fail(const char* why) {
  std::fprintf(stderr, "fuzz_sensor_stream: %s\n", why);
  std::abort();
}

bool decode(const std::uint8_t* p, formation_sensor_t* m) {
  return formation_sensor_t_decode(p, 0, static_cast<int>(kPacket), m) == static_cast<int>(kPacket);
}

void encode(const formation_sensor_t& m, std::uint8_t* p) {
  if (formation_sensor_t_encode(p, 0, static_cast<int>(kPacket), &m) != static_cast<int>(kPacket)) {
    fail("encode failed");
  }
}

// A plausible packet of the lockstep plant at `step`: the paper's 7178 km leader, the follower
// 2 km away, a unit quaternion; dt = 0.1 s.
formation_sensor_t plausible(std::int64_t step) {
  formation_sensor_t m{};
  m.step = step;
  m.dt = 0.1;
  m.t = static_cast<double>(step) * m.dt;
  const double r = 7.1781363e6, v = 7451.9;
  m.leader_r[0] = r;
  m.leader_v[1] = v;
  m.X[0] = r;
  m.X[1] = 2000.0;
  m.Xd[1] = v;
  m.Xd[2] = 2.0;
  m.u[0] = 0.0707372;
  m.u[1] = 0.991544;
  m.u[2] = 0.1024636;
  m.u[3] = 0.0365786;
  const double n = std::sqrt(m.u[0] * m.u[0] + m.u[1] * m.u[1] + m.u[2] * m.u[2] + m.u[3] * m.u[3]);
  for (double& q : m.u) q /= n;
  m.ud[0] = -5.6671227e-4;
  return m;
}

// Step arithmetic of the mutator wraps (a mutated step may be INT64_MAX).
std::int64_t plus(std::int64_t a, std::int64_t b) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}

void set_consistent_time(formation_sensor_t* m) { m->t = static_cast<double>(m->step) * m->dt; }

double* pick_double(fuzz::Rng& r, formation_sensor_t* m) {
  double* all[] = {&m->t,        &m->dt,       &m->leader_r[0], &m->leader_r[1], &m->leader_r[2],
                   &m->leader_v[0], &m->leader_v[1], &m->leader_v[2], &m->X[0], &m->X[1], &m->X[2],
                   &m->Xd[0],    &m->Xd[1],    &m->Xd[2],       &m->u[0],        &m->u[1],
                   &m->u[2],     &m->u[3],     &m->ud[0],       &m->ud[1],       &m->ud[2], &m->ud[3]};
  return all[r.below(sizeof all / sizeof all[0])];
}

void scale3(double (&v)[3], double s) {
  for (double& x : v) x *= s;
}

// One field change, aimed at a check of validate_sensor or the step window.
void mutate_fields(fuzz::Rng& r, const io::SensorLimits& lim, formation_sensor_t* m, std::int64_t prev_step) {
  switch (r.below(10)) {
    case 0: {  // step around the window of the previous packet
      const std::int64_t d[] = {0, 1, 2, -1, lim.max_step_gap, lim.max_step_gap + 1, 1000000000};
      m->step = plus(prev_step, d[r.below(7)]);
      if (!r.chance(4)) set_consistent_time(m);
      break;
    }
    case 1:
      m->step = fuzz::hostile_int64(r);
      if (r.chance(2)) set_consistent_time(m);
      break;
    case 2:
      *pick_double(r, m) = fuzz::hostile_double(r);
      break;
    case 3: {  // dt at its bounds, t kept consistent
      m->dt = fuzz::near_bound(r, r.chance(2) ? lim.min_dt : lim.max_dt);
      set_consistent_time(m);
      break;
    }
    case 4:  // t off by about the tolerance
      m->t = static_cast<double>(m->step) * m->dt +
             (r.chance(2) ? 1.0 : -1.0) * fuzz::near_bound(r, lim.time_tolerance * (1.0 + std::fabs(m->t)));
      break;
    case 5: {  // quaternion norm^2 = 1 +- about the tolerance
      const double s = std::sqrt(1.0 + (r.chance(2) ? 1.0 : -1.0) * fuzz::near_bound(r, lim.quaternion_norm_tolerance));
      for (double& q : m->u) q *= s;
      break;
    }
    case 6: {  // leader or follower radius near a limit
      double(&v)[3] = r.chance(2) ? m->X : m->leader_r;
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (n > 0.0) scale3(v, fuzz::near_bound(r, r.chance(2) ? lim.min_radius : lim.max_radius) / n);
      break;
    }
    case 7: {  // a speed or the quaternion rate near its limit
      double(&v)[3] = r.chance(2) ? m->Xd : m->leader_v;
      const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
      if (n > 0.0) scale3(v, fuzz::near_bound(r, lim.max_speed) / n);
      if (r.chance(2)) m->ud[r.below(4)] = fuzz::near_bound(r, lim.max_quaternion_rate);
      break;
    }
    case 8: {  // separation near its limit
      const double d = fuzz::near_bound(r, lim.max_separation);
      for (int i = 0; i < 3; ++i) m->X[i] = m->leader_r[i];
      m->X[r.below(3)] += d;
      break;
    }
    default:
      m->flags = static_cast<std::int32_t>(r.next());
      break;
  }
}

std::size_t generate(fuzz::Rng& r, std::uint8_t* data, std::size_t max_size) {
  const std::size_t want = 1 + r.below(12);
  std::size_t n = 0;
  const std::int64_t start = r.chance(2) ? 0 : static_cast<std::int64_t>(r.below(100000));
  for (; n < want && (n + 1) * kRecord <= max_size; ++n) {
    data[n * kRecord] = static_cast<std::uint8_t>(r.below(4));
    encode(plausible(start + static_cast<std::int64_t>(n)), data + n * kRecord + 1);
  }
  return n * kRecord;
}

}  // namespace

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  fuzz::Rng r(seed);
  const io::SensorLimits lim{};
  std::size_t n = size / kRecord;
  formation_sensor_t m{};
  if (n == 0 || !decode(data + 1, &m) || r.chance(64)) return generate(r, data, max_size);
  const std::size_t max_n = max_size / kRecord < kMaxRecords ? max_size / kRecord : kMaxRecords;
  std::size_t i = r.below(n);
  std::uint8_t* rec = data + i * kRecord;
  formation_sensor_t prev{};
  const std::int64_t prev_step = (i > 0 && decode(rec - kRecord + 1, &prev)) ? prev.step : -1;
  switch (r.below(8)) {
    case 0:
    case 1:
    case 2: {  // change fields of one packet (one to three)
      if (!decode(rec + 1, &m)) break;
      for (std::size_t k = 1 + r.below(3); k > 0; --k) mutate_fields(r, lim, &m, prev_step);
      encode(m, rec + 1);
      break;
    }
    case 3:  // append the plausible next packet(s)
    case 4: {
      if (!decode(data + (n - 1) * kRecord + 1, &m)) break;
      for (std::size_t k = 1 + r.below(4); k > 0 && n < max_n; --k, ++n) {
        m.step = plus(m.step, 1);
        set_consistent_time(&m);
        data[n * kRecord] = static_cast<std::uint8_t>(r.below(4));
        encode(m, data + n * kRecord + 1);
      }
      break;
    }
    case 5: {  // append a run of agreeing step-jump packets (a restarted plant, or a forger)
      if (!decode(data + (n - 1) * kRecord + 1, &m)) break;
      m.step = plus(m.step, lim.max_step_gap + 1 + static_cast<std::int64_t>(r.below(1000)));
      if (r.chance(2)) data[(n - 1) * kRecord] |= 1u;  // a tick of silence before the run, or none
      for (std::size_t k = lim.resync_packets - 1 + r.below(3); k > 0 && n < max_n; --k, ++n) {
        set_consistent_time(&m);
        data[n * kRecord] = 0;
        encode(m, data + n * kRecord + 1);
        m.step = plus(m.step, 1 + static_cast<std::int64_t>(r.below(static_cast<std::size_t>(lim.max_step_gap) + 2)));
      }
      break;
    }
    case 6:  // drop one packet, or change the ticks after it
      if (r.chance(2) && n > 1) {
        std::memmove(rec, rec + kRecord, (n - i - 1) * kRecord);
        --n;
      } else {
        rec[0] = static_cast<std::uint8_t>(r.next());
      }
      break;
    default:  // byte-level damage to one packet (the fingerprint and lengths too)
      (void)LLVMFuzzerMutate(rec, kRecord, kRecord);
      break;
  }
  return n * kRecord;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static ex::GncCycle cycle;
  const formation_sensor_t probe{};
  if (formation_sensor_t_encoded_size(&probe) != static_cast<int>(kPacket)) fail("packet size");
  ex::GncConfig config{};
  if (!cycle.init(config)) fail("init");
  const io::SensorLimits& lim = config.limits;
  std::int64_t last = -1;           // last accepted step (model of the window)
  std::uint32_t since_accept = 0;   // packets offered since the last accepted one
  std::uint32_t offered = 0;
  std::uint64_t tick = 0;
  std::int64_t last_accept_ns = 0;  // model clock of the last accepted packet
  ex::CycleOutput out{};
  for (std::size_t off = 0; off + kRecord <= size && off < kMaxRecords * kRecord; off += kRecord) {
    formation_sensor_t m{};
    if (formation_sensor_t_decode(data + off + 1, 0, static_cast<int>(kPacket), &m) < 0) continue;
    ++offered;
    const std::uint32_t resyncs = cycle.counters().sensor_resyncs;
    const std::int64_t now_ns = static_cast<std::int64_t>(tick) * config.base_period_ns;
    const bool live = now_ns - last_accept_ns < config.base_period_ns;
    const io::SensorCheck c = cycle.offer_sensor(m, now_ns);
    const bool next = last < 0 || m.step == plus(last, 1);
    if (c == io::SensorCheck::kJumpWhileLive && (next || !live)) fail("jump while live misjudged");
    if (c == io::SensorCheck::kOk) {
      if (!next && live) fail("a step past the next one accepted while the stream was live");
      if (io::validate_sensor(m, lim, -1) != io::SensorCheck::kOk) fail("accepted an invalid packet");
      const double q = m.u[0] * m.u[0] + m.u[1] * m.u[1] + m.u[2] * m.u[2] + m.u[3] * m.u[3];
      if (!std::isfinite(q) || std::fabs(q - 1.0) > lim.quaternion_norm_tolerance) fail("quaternion");
      if (m.step <= last) fail("accepted a step not after the last accepted one");
      if (last >= 0 && m.step - last > lim.max_step_gap) {  // outside the window: a re-sync only
        if (cycle.counters().sensor_resyncs != resyncs + 1) fail("jump accepted without a re-sync");
        if (since_accept + 1 < lim.resync_packets) fail("re-sync after fewer than resync_packets packets");
      }
      last = m.step;
      last_accept_ns = now_ns;
      since_accept = 0;
    } else {
      ++since_accept;
    }
    for (unsigned k = data[off] & 3u; k > 0; --k) cycle.step(++tick, &out);
  }
  const auto& cn = cycle.counters();
  if (cn.sensor_accepted + cn.sensor_rejected_total() != offered) fail("a packet not counted once");
  return 0;
}
