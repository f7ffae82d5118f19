#include "executive/gnc_cycle.hpp"

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/formation_keeping/orbit_constraints.hpp"
#include "gnc/orbit/hill_frame.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "executive/sensor_boundary.hpp"
#include "gnc/formation_keeping/hold_predictor.hpp"
#include "gnc/formation_keeping/pd_reference.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/planar_geometry.hpp"
#include "gnc/reconfiguration/replan.hpp"

namespace fsw::executive {

bool GncCycle::init(const GncConfig& config) {
  config_ = config;
  modes_ = ModeManager{};
  plan_ = gnc::reconfiguration::MinEnergyPlan{};
  plan_epoch_ = 0.0;
  bool plan_ok = false;
  if (config_.reconfig.enabled) {
    // The plan of Sec. 4: the printed position at t = 0 on the leader-centred ellipse,
    // Eqs. 61-73 target, Eqs. 56-57 input.
    namespace rc = gnc::reconfiguration;
    const ReconfigConfig& r = config_.reconfig;
    const rc::ReconfigurationProblem pr = rc::centred_ellipse_problem(r.omega, r.x_i, r.y_i, r.a_final, r.psi_offset);
    plan_ok = std::isfinite(r.max_thrust) && r.max_thrust > 0.0 &&
              rc::plan_for_times(pr, r.t0, r.tf, plan_) == gnc::Status::kOk;
  }
  modes_.set_reconfig_available(plan_ok);
  counters_ = GncCounters{};
  have_pending_ = false;
  last_step_ = -1;
  stale_run_ = 0;
  failure_run_ = 0;
  pd_active_ = false;
  rho0_profile_.reset(SmoothProfile<1>::Vector(config_.fk.rho0));
  phase_hold_ = false;
  target_profile_.reset(gnc::Vec3::Zero());
  target_ = gnc::fk::TargetOffset{};
  (void)modes_.request(Mode::kStandby, ModeReason::kInit, 0);
  if (config_.initial_mode != Mode::kStandby) {
    (void)modes_.request(config_.initial_mode, ModeReason::kCommand, 0);
  }
  return plan_ok || !config_.reconfig.enabled;
}

io::SensorCheck GncCycle::offer_sensor(const formation_sensor_t& m) {
  const io::SensorCheck c = io::validate_sensor(m, config_.limits, last_step_);
  if (c != io::SensorCheck::kOk) {
    ++counters_.sensor_rejected[static_cast<std::size_t>(c)];
    return c;
  }
  ++counters_.sensor_accepted;
  last_step_ = m.step;
  pending_ = to_measurement(m);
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
  const gnc::Measurement& m = pending_;
  out->step = m.step;
  out->t = m.t;
  out->law = gnc::fk::ControlOutput{};
  out->reconfig = ReconfigTelemetry{};
  out->pd = PdTelemetry{};
  out->force_eci.setZero();
  out->torque_body.setZero();
  io::ThrusterCommand cmd{};
  if (modes_.mode() == Mode::kKeep) {
    sample_parameters(config_.midpoint_hold ? 0.5 * m.dt : 0.0);
    compute_keep(m, out);
    advance_parameters(m.dt);
    const AllocationResult a = allocate(out->force_body_for_allocation, out->torque_body,
                                        config_.max_thrust);
    if (a.status == AllocationStatus::kSaturated) {
      ++counters_.saturations;
    }
    cmd.thrust_n = a.thrust;
  } else if (modes_.mode() == Mode::kReconfig) {
    pd_active_ = false;
    compute_reconfig(m, out, &cmd);
  } else {
    pd_active_ = false;
    held_ = gnc::fk::HeldCommand{};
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

void GncCycle::compute_keep(const gnc::Measurement& m, CycleOutput* out) {
  const double h = config_.midpoint_hold ? 0.5 * m.dt : 0.0;
  const gnc::fk::HoldPrediction p = gnc::fk::predict_hold(m, h, config_.fk.mass, held_);
  const gnc::fk::TargetState target =  // the leader's centre (Section V), plus the commanded offset
      gnc::fk::target_from_leader(p.leader, gnc::gravity_j2(p.leader.r), target_);
  const gnc::Status s =
      gnc::fk::evaluate_formation_keeping(config_.fk, m.t + h, p.leader, p.follower, target, &out->law);
  if (s != gnc::Status::kOk) {
    law_failed(m.step);
    out->force_body_for_allocation.setZero();
    out->torque_body.setZero();
    return;
  }
  failure_run_ = 0;
  out->force_eci = out->law.force_eci + pd_step(m, h, out);
  out->torque_body = out->law.torque_body;
  out->force_body_for_allocation = gnc::quat_T(p.follower.u) * out->force_eci;
  held_.force_eci = out->force_eci;
  held_.accel_u = out->law.accel_u;
}

gnc::Vec3 GncCycle::pd_step(const gnc::Measurement& m, double h, CycleOutput* out) {
  if (!config_.pd.enabled) {
    return gnc::Vec3::Zero();
  }
  if (!pd_active_) {  // KEEP entry (or a reset): the reference starts at the measured state
    pd_ref_ = gnc::fk::pd_reference_at(m);
    pd_active_ = true;
    ++counters_.pd_resets;
  }
  gnc::fk::PdResult r;
  const gnc::Status s = gnc::fk::pd_reference_step(config_.fk, config_.pd.gains, target_, m, h, held_, &pd_ref_,
                                                   &r, &pd_scratch_);
  out->pd.error = r.error;
  out->pd.error_rate = r.error_rate;
  if (s != gnc::Status::kOk) {  // the law failed at the reference: restart it from the next measured state
    pd_active_ = false;
    return gnc::Vec3::Zero();
  }
  out->pd.active = true;
  out->pd.force_eci = r.force;
  return r.force;
}

bool GncCycle::set_rho0(double rho0_m) {
  if (!std::isfinite(rho0_m) || !(rho0_m > 0.0)) {
    return false;
  }
  if (config_.rho0_change_keeps_phase && last_step_ >= 0 &&
      config_.fk.orbit == gnc::fk::OrbitConstraintKind::kProjectedCircularOrbit) {
    // The follower's phase angle on the circle and its rate, from the latest packet (Hill frame).
    const gnc::LeaderKinematics lk = gnc::leader_kinematics_j2(pending_.leader_r, pending_.leader_v, config_.fk.gravity);
    const gnc::HillFrame hill = gnc::hill_frame(lk);
    const gnc::fk::HillRelative rel = gnc::fk::hill_relative(hill, lk, pending_.X, pending_.Xd);
    const double r2 = rel.p(1) * rel.p(1) + rel.p(2) * rel.p(2);
    if (!(r2 > 0.0)) {
      return false;
    }
    const double w0 = (rel.p(1) * rel.pd(2) - rel.p(2) * rel.pd(1)) / r2;
    const double t = pending_.t;
    config_.fk.omega0 = w0;
    config_.fk.phase0 = std::atan2(rel.p(2), rel.p(1)) - w0 * t;
    config_.fk.orbit = gnc::fk::OrbitConstraintKind::kThreeAxis;
    phase_hold_ = true;
  }
  rho0_profile_.command(SmoothProfile<1>::Vector(rho0_m), config_.rho0_rate);
  return true;
}

bool GncCycle::set_gains(double alpha, double beta) {
  if (!std::isfinite(alpha) || !std::isfinite(beta) || !(alpha > 0.0) || !(beta > 0.0)) {
    return false;
  }
  for (auto& g : config_.fk.gains) {  // every constraint row, as the scenario files set them
    g.alpha = alpha;
    g.beta = beta;
  }
  return true;
}

bool GncCycle::set_target_offset(const gnc::Vec3& offset_eci) {
  if (!gnc::all_finite(offset_eci)) {
    return false;
  }
  target_profile_.command(offset_eci, config_.target_rate);
  return true;
}

bool GncCycle::start_reconfig(double size_m, double duration_s) {
  if (!config_.reconfig.enabled || last_step_ < 0 ||
      (modes_.mode() != Mode::kStandby && modes_.mode() != Mode::kKeep)) {
    return false;
  }
  constexpr double kLeadS = 10.0;  // the command is acknowledged well before the thrusters start
  namespace rc = gnc::reconfiguration;
  rc::ReplanResult r;
  if (rc::replan_reconfiguration(config_.reconfig.omega, pending_, rc::ReplanRequest{size_m, duration_s, kLeadS},
                                 &r) != gnc::Status::kOk) {
    ++counters_.replan_failures;
    return false;
  }
  plan_ = r.plan;
  plan_epoch_ = r.epoch;
  ++counters_.replans;
  return modes_.request(Mode::kReconfig, ModeReason::kCommand, static_cast<std::uint64_t>(last_step_));
}

void GncCycle::sample_parameters(double h) {
  const SmoothProfile<1>::Sample r = rho0_profile_.ahead(h);
  config_.fk.rho0 = r.value(0);
  config_.fk.rho0_rate = r.rate(0);
  config_.fk.rho0_accel = r.accel(0);
  const SmoothProfile<3>::Sample t = target_profile_.ahead(h);
  target_ = gnc::fk::TargetOffset{t.value, t.rate, t.accel};
}

void GncCycle::advance_parameters(double dt) {
  rho0_profile_.advance(dt);
  target_profile_.advance(dt);
  if (phase_hold_ && !rho0_profile_.active()) {
    config_.fk.orbit = gnc::fk::OrbitConstraintKind::kProjectedCircularOrbit;  // change complete
    phase_hold_ = false;
  }
}

void GncCycle::law_failed(std::int64_t step) {
  ++counters_.gnc_failures;
  ++failure_run_;
  pd_active_ = false;  // the reference was not advanced: restart it from the next measured state
  held_ = gnc::fk::HeldCommand{};
  if (failure_run_ >= config_.failure_limit) {
    (void)modes_.request(Mode::kSafe, ModeReason::kGncFailure, static_cast<std::uint64_t>(step));
  }
}

void GncCycle::compute_reconfig(const gnc::Measurement& m, CycleOutput* out, io::ThrusterCommand* cmd) {
  namespace rc = gnc::reconfiguration;
  const ReconfigConfig& r = config_.reconfig;
  ReconfigTelemetry& tel = out->reconfig;
  tel.t = m.t;
  cmd->thrust_n.fill(0.0);
  held_ = gnc::fk::HeldCommand{};
  const double tp = m.t - plan_epoch_;  // the plan's clock (0 for the scenario's own plan)
  if (tp >= plan_.tf) {
    failure_run_ = 0;
    (void)modes_.request(Mode::kStandby, ModeReason::kComplete, static_cast<std::uint64_t>(m.step));
    return;
  }
  rc::PlanarGeometry g;
  if (!rc::flyable_geometry(m.leader_r, m.leader_v, m.u, r.omega, &g)) {
    law_failed(m.step);
    return;
  }
  tel.psi = g.psi;
  tel.psi_dot = gnc::body_rate(m.u, m.ud)(2) - g.omega_leader;  // Eq. (30)
  if (tp < plan_.t0) {
    failure_run_ = 0;
    return;  // before the manoeuvre: hold (zero thrust)
  }
  const gnc::Status s = rc::controller_step(plan_, r.vehicle, r.step, tp, {tel.psi, tel.psi_dot}, tel.law);
  if (s != gnc::Status::kOk) {
    law_failed(m.step);
    return;
  }
  failure_run_ = 0;
  tel.active = true;
  ++counters_.reconfig_steps;
  if (tel.law.allocation.negative_requested) {
    ++counters_.reconfig_negative;
  }
  if (tel.law.torque_limited) {
    ++counters_.reconfig_torque_limited;
  }
  double f1 = tel.law.allocation.f1;
  double f2 = tel.law.allocation.f2;
  const double fmax = f1 > f2 ? f1 : f2;
  if (fmax > r.max_thrust) {  // one factor: direction and torque/force ratio kept
    const double k = r.max_thrust / fmax;
    f1 *= k;
    f2 *= k;
    ++counters_.saturations;
  }
  tel.f1 = f1;
  tel.f2 = f2;
  cmd->thrust_n[interfaces::kReconfigSlotF1] = f1;
  cmd->thrust_n[interfaces::kReconfigSlotF2] = f2;
  out->force_eci = (f1 + f2) * g.bx;
  out->torque_body = gnc::Vec3(0.0, 0.0, rc::thrust_torque(r.vehicle, f1, f2));
}

}  // namespace fsw::executive
