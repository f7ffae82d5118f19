#include "executive/gnc_cycle.hpp"

#include "gnc/attitude/quaternion.hpp"
#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::executive {
namespace {

template <int N>
gnc::Vec<N> to_vec(const double (&a)[N]) {
  gnc::Vec<N> v;
  for (int i = 0; i < N; ++i) {
    v(i) = a[i];
  }
  return v;
}

}  // namespace

void GncCycle::init(const GncConfig& config) {
  config_ = config;
  modes_ = ModeManager{};
  counters_ = GncCounters{};
  have_pending_ = false;
  last_step_ = -1;
  stale_run_ = 0;
  failure_run_ = 0;
  (void)modes_.request(Mode::kStandby, ModeReason::kInit, 0);
  if (config_.initial_mode != Mode::kStandby) {
    (void)modes_.request(config_.initial_mode, ModeReason::kCommand, 0);
  }
}

io::SensorCheck GncCycle::offer_sensor(const formation_sensor_t& m) {
  const io::SensorCheck c = io::validate_sensor(m, config_.limits, last_step_);
  if (c != io::SensorCheck::kOk) {
    ++counters_.sensor_rejected[static_cast<std::size_t>(c)];
    return c;
  }
  ++counters_.sensor_accepted;
  last_step_ = m.step;
  pending_ = m;
  have_pending_ = true;
  return c;
}

void GncCycle::step(std::uint64_t tick, CycleOutput* out) {
  out->command_ready = false;
  if (!have_pending_) {
    if (last_step_ < 0) {
      return;  // nothing received yet: data cannot be stale before it has started
    }
    ++counters_.stale_ticks;
    ++stale_run_;
    if (stale_run_ >= config_.stale_limit && modes_.mode() != Mode::kSafe) {
      (void)modes_.request(Mode::kSafe, ModeReason::kStaleSensor, tick);
    }
    return;
  }
  have_pending_ = false;
  stale_run_ = 0;
  const formation_sensor_t& m = pending_;
  out->step = m.step;
  out->t = m.t;
  out->law = gnc::fk::ControlOutput{};
  out->force_eci.setZero();
  out->torque_body.setZero();
  io::ThrusterCommand cmd{};
  if (modes_.mode() == Mode::kKeep) {
    compute_keep(m, out);
    const AllocationResult a = allocate(out->force_body_for_allocation, out->torque_body,
                                        config_.max_thrust);
    if (a.status == AllocationStatus::kSaturated) {
      ++counters_.saturations;
    }
    cmd.thrust_n = a.thrust;
  } else {
    last_force_eci_.setZero();
    last_accel_u_.setZero();
  }
  cmd.seq = static_cast<std::uint8_t>(m.step % interfaces::can::kSeqModulo);
  cmd.mode = modes_.mode();
  out->command = cmd;
  if (io::encode_thruster_command(cmd, &out->frames) != io::CodecStatus::kOk) {
    ++counters_.encode_failures;
    cmd.thrust_n.fill(0.0);  // cannot fail: zero is always encodable
    (void)io::encode_thruster_command(cmd, &out->frames);
    out->command = cmd;
  }
  out->command_ready = true;
}

void GncCycle::compute_keep(const formation_sensor_t& m, CycleOutput* out) {
  const double h = config_.midpoint_hold ? 0.5 * m.dt : 0.0;
  const double mass = config_.fk.mass;
  gnc::fk::LeaderState leader;
  gnc::fk::FollowerState follower;
  const gnc::Vec3 rL = to_vec(m.leader_r);
  const gnc::Vec3 vL = to_vec(m.leader_v);
  const gnc::Vec3 X = to_vec(m.X);
  const gnc::Vec3 Xd = to_vec(m.Xd);
  const gnc::Vec4 u = to_vec(m.u);
  const gnc::Vec4 ud = to_vec(m.ud);
  const gnc::Vec3 aL = gnc::gravity_j2(rL);
  const gnc::Vec3 aF = gnc::gravity_j2(X) + last_force_eci_ / mass;
  leader.r = rL + vL * h + 0.5 * h * h * aL;
  leader.v = vL + aL * h;
  follower.X = X + Xd * h + 0.5 * h * h * aF;
  follower.Xd = Xd + aF * h;
  follower.u = u + ud * h + 0.5 * h * h * last_accel_u_;
  follower.ud = ud + last_accel_u_ * h;
  gnc::fk::TargetState target;  // the leader's centre (Section V)
  target.pos = leader.r;
  target.vel = leader.v;
  target.acc = gnc::gravity_j2(leader.r);

  const gnc::Status s = gnc::fk::evaluate_formation_keeping(config_.fk, m.t + h, leader, follower,
                                                            target, &out->law);
  if (s != gnc::Status::kOk) {
    ++counters_.gnc_failures;
    ++failure_run_;
    last_force_eci_.setZero();
    last_accel_u_.setZero();
    out->force_body_for_allocation.setZero();
    out->torque_body.setZero();
    if (failure_run_ >= config_.failure_limit) {
      (void)modes_.request(Mode::kSafe, ModeReason::kGncFailure, static_cast<std::uint64_t>(m.step));
    }
    return;
  }
  failure_run_ = 0;
  out->force_eci = out->law.force_eci;
  out->torque_body = out->law.torque_body;
  out->force_body_for_allocation = gnc::quat_T(follower.u) * out->law.force_eci;
  last_force_eci_ = out->law.force_eci;
  last_accel_u_ = out->law.accel_u;
}

}  // namespace fsw::executive
