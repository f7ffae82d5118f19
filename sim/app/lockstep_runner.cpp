#include "app/lockstep_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>

#include "gnc/attitude/quaternion.hpp"
#include "interfaces/can_bus.hpp"

namespace fsw::sim {
namespace {

namespace bus = interfaces::can;

// The command frame as logged: stamped with the packet's time, from the fsw (source 1).
formation_can_frame_t logged_frame(const io::CanFrame& f, double t) {
  formation_can_frame_t lf{};
  lf.utime = static_cast<std::int64_t>(std::llround(t * 1e6));
  lf.source = 1;
  lf.id = static_cast<std::int32_t>(f.id);
  lf.dlc = static_cast<std::int8_t>(f.dlc);
  std::memcpy(lf.data, f.data.data(), 8);
  return lf;
}

}  // namespace

LockstepRunner::LockstepRunner(const LockstepSettings& settings, SilPlant& plant, const SilLinks& links,
                               LcmLogWriter& log)
    : s_(settings),
      plant_(plant),
      links_(links),
      log_(log),
      sensor_out_(links.out, "SIL_SENSOR", &formation_sensor_t_encode),
      rng_(settings.noise.seed) {
  // Reserved for the usual run; a longer one grows them (the plant, not the flight code).
  const auto expected = static_cast<std::size_t>(std::min<std::int64_t>(s_.n_steps + 1, std::int64_t{1} << 22));
  r_.latency_us.reserve(expected);
  r_.fsw_cycle_us.reserve(expected);
  step_frames_.reserve(64);
  step_status_.reserve(16);
}

bool LockstepRunner::subscribe_status() {
  return status_in_.subscribe(links_.in, "FSW_STATUS", &formation_fsw_status_t_decode,
                              &formation_fsw_status_t_encoded_size);
}

bool LockstepRunner::wait_for_fsw(double seconds, const volatile std::sig_atomic_t& stop) {
  // Start only once the fsw is on the bus (its housekeeping heartbeat), so that step 0 is not
  // published into the void.
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  bool alive = false;
  while (!alive && Clock::now() < until && stop == 0) {
    io::CanFrame f{};
    if (links_.can->receive(&f, 10000) == io::RxStatus::kFrame) {
      io::Heartbeat hb{};
      alive = io::decode_heartbeat(f, &hb) == io::CodecStatus::kOk;
    }
    if (links_.socketcan) (void)links_.in->poll(0);
  }
  formation_fsw_status_t ignored{};
  while (status_in_.pop(&ignored)) {
  }
  return alive;
}

gnc::Vec3 LockstepRunner::gauss3(double sigma) {
  return gnc::Vec3(sigma * normal_(rng_), sigma * normal_(rng_), sigma * normal_(rng_));
}

// The packet of step k: the truth state, plus the sensor errors when noise is on.
formation_sensor_t LockstepRunner::sensor_packet(std::int64_t k) {
  const PlantState x = plant_.eci_state();
  formation_sensor_t m{};
  m.step = k + s_.k0;
  m.dt = s_.dt;
  m.t = static_cast<double>(m.step) * s_.dt;
  m.flags = k == s_.n_steps ? 1 : 0;
  gnc::Vec3 X = x.X, Xd = x.Xd;
  gnc::Vec4 u = x.u;
  gnc::Vec3 w = x.w;
  if (s_.noise.enabled) {
    X += gauss3(s_.noise.position);
    Xd += gauss3(s_.noise.velocity);
    u = (u + 0.5 * gnc::quat_E1(u).transpose() * gauss3(s_.noise.attitude)).normalized();
    w += gauss3(s_.noise.rate);
  }
  const gnc::Vec4 ud = 0.5 * gnc::quat_E1(u).transpose() * w;  // Eq. (20) inverted
  for (int i = 0; i < 3; ++i) {
    m.leader_r[i] = x.leader_r(i);
    m.leader_v[i] = x.leader_v(i);
    m.X[i] = X(i);
    m.Xd[i] = Xd(i);
  }
  for (int i = 0; i < 4; ++i) {
    m.u[i] = u(i);
    m.ud[i] = ud(i);
  }
  return m;
}

void LockstepRunner::drain_status() {
  formation_fsw_status_t st{};
  while (status_in_.pop(&st)) {
    r_.last_status = st;
    r_.have_status = true;
    r_.fsw_cycle_us.push_back(static_cast<double>(st.compute_ns) / 1e3);
    plant_.record_status(st);
    st.compute_ns = 0;  // wall-clock fields: zeroed in the log so that it is reproducible
    st.overruns = 0;
    step_status_.push_back(st);
  }
}

void LockstepRunner::take_frame(const io::CanFrame& f, const formation_sensor_t& m, Clock::time_point t_pub,
                                bool* complete, Thrusts* thrust) {
  if (f.id == bus::kHeartbeatId) {
    ++r_.heartbeats;  // not logged: when they fall relative to steps depends on start-up timing
    return;
  }
  step_frames_.push_back(logged_frame(f, m.t));
  if (assembler_.accept(f) != io::ThrusterCommandAssembler::Result::kComplete) return;
  if (assembler_.command().seq == static_cast<std::uint8_t>(m.step % bus::kSeqModulo)) {
    *complete = true;
    *thrust = assembler_.command().thrust_n;
    r_.latency_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t_pub).count());
  } else {
    ++r_.late_sets;
  }
}

// Bounded wait, until the deadline: for the command set and the status that close step k.
bool LockstepRunner::wait_for_command(const formation_sensor_t& m, Clock::time_point t_pub,
                                      Clock::time_point deadline, Thrusts* thrust,
                                      const volatile std::sig_atomic_t& stop) {
  bool complete = false;
  auto status_done = [&]() { return r_.have_status && r_.last_status.step == m.step; };
  while (!(complete && status_done()) && Clock::now() < deadline && stop == 0) {
    const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now()).count();
    io::CanFrame f{};
    const auto rs = links_.can->receive(&f, std::min<std::int64_t>(left, links_.socketcan ? 200 : 2000));
    if (links_.socketcan) (void)links_.in->poll(0);
    drain_status();
    if (rs == io::RxStatus::kFrame) take_frame(f, m, t_pub, &complete, thrust);
  }
  return complete;
}

void LockstepRunner::flush_step_log(double t) {
  for (const auto& lf : step_frames_) {
    log_.write("CAN0", t, lf, &formation_can_frame_t_encode, &formation_can_frame_t_encoded_size);
  }
  for (const auto& st : step_status_) {
    log_.write("FSW_STATUS", t, st, &formation_fsw_status_t_encode, &formation_fsw_status_t_encoded_size);
  }
  step_frames_.clear();
  step_status_.clear();
  log_.flush();
}

// False once the fsw is lost (max_missed steps in a row without a command set).
bool LockstepRunner::count_miss(bool complete, std::int64_t k) {
  if (complete) {
    consecutive_missed_ = 0;
    return true;
  }
  ++r_.missed;
  ++consecutive_missed_;
  if (consecutive_missed_ < s_.max_missed) return true;
  r_.fsw_lost = true;
  std::fprintf(stderr, "sim: no command from the fsw for %lld consecutive steps (step %lld): fsw lost, stopping\n",
               static_cast<long long>(consecutive_missed_), static_cast<long long>(k));
  return false;
}

void LockstepRunner::account(const StepUse& use) {
  r_.delta_v += use.delta_v;
  r_.energy += use.energy;
  r_.impulse += use.impulse;
  r_.limited_steps += use.limited ? 1 : 0;
}

void LockstepRunner::progress(std::int64_t k, double t, Clock::time_point wall0, int* last_pct) const {
  const int pct = static_cast<int>(100 * k / std::max<std::int64_t>(1, s_.n_steps));
  if (s_.quiet || pct / 5 == *last_pct / 5) return;
  *last_pct = pct;
  plant_.print_progress(stderr, pct, t, r_.missed, std::chrono::duration<double>(Clock::now() - wall0).count());
}

RunRecord LockstepRunner::run(const volatile std::sig_atomic_t& stop) {
  const auto wall0 = Clock::now();
  std::int64_t k = 0;
  int last_pct = -1;
  for (; k <= s_.n_steps; ++k) {
    if (stop != 0) {
      r_.interrupted = true;
      break;
    }
    plant_.record_truth(k, s_.n_steps);  // of the state the command for step k will act on
    const formation_sensor_t m = sensor_packet(k);
    log_.write("SIL_SENSOR", m.t, m, &formation_sensor_t_encode, &formation_sensor_t_encoded_size);
    const auto t_pub = Clock::now();
    if (!sensor_out_.publish(m)) {
      std::fprintf(stderr, "sim: LCM publish failed at step %lld\n", static_cast<long long>(k));
    }
    const auto deadline = s_.realtime > 0.0
                              ? wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                            (static_cast<double>(k) + 1.0) * s_.dt / s_.realtime))
                              : t_pub + std::chrono::milliseconds(s_.step_timeout_ms);
    Thrusts thrust{};
    const bool complete = wait_for_command(m, t_pub, deadline, &thrust, stop);
    flush_step_log(m.t);
    if (k == s_.n_steps) break;  // last packet (flagged): its command is not applied
    if (!complete) thrust.fill(0.0);
    if (!count_miss(complete, k)) break;
    if (s_.realtime > 0.0) std::this_thread::sleep_until(deadline);
    account(plant_.advance(s_.dt, thrust, complete));
    progress(k, m.t, wall0, &last_pct);
  }
  r_.wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  r_.steps_done = k;
  r_.frames_rejected = assembler_.counters().frames_rejected;
  return r_;
}

}  // namespace fsw::sim
