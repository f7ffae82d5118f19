#include "executive/modes/keep_mode.hpp"

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/formation_keeping/orbit_constraints.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::executive {

void KeepMode::init(GncConfig* config) {
  config_ = config;
  enter();
  rho0_profile_.reset(SmoothProfile<1>::Vector(config_->fk.rho0));
  phase_hold_ = false;
  target_profile_.reset(gnc::Vec3::Zero());
  target_ = gnc::fk::TargetOffset{};
}

void KeepMode::enter() noexcept {
  pd_active_ = false;  // the reference restarts from the next measured state
  held_ = gnc::fk::HeldCommand{};
}

LawOutcome KeepMode::step(const gnc::Measurement& m, CycleOutput& out, GncCounters& counters,
                          ModeCommand& cmd) noexcept {
  const double h = config_->midpoint_hold ? 0.5 * m.dt : 0.0;
  sample_parameters(h);
  const bool ok = evaluate(m, h, out, counters);
  advance_parameters(m.dt);
  cmd.actuation = Actuation::kAllocate;
  cmd.force_body = out.force_body_for_allocation;
  cmd.torque_body = out.torque_body;
  return ok ? LawOutcome::kOk : LawOutcome::kFailed;
}

bool KeepMode::evaluate(const gnc::Measurement& m, double h, CycleOutput& out, GncCounters& counters) {
  const gnc::fk::HoldPrediction p = gnc::fk::predict_hold(m, h, config_->fk.mass, held_);
  const gnc::fk::TargetState target =  // the leader's centre (Section V), plus the commanded offset
      gnc::fk::target_from_leader(p.leader, gnc::gravity_j2(p.leader.r), target_);
  const gnc::Status s =
      gnc::fk::evaluate_formation_keeping(config_->fk, m.t + h, p.leader, p.follower, target, &out.law);
  if (s != gnc::Status::kOk) {
    enter();  // the reference was not advanced: restart it from the next measured state
    out.force_body_for_allocation.setZero();
    out.torque_body.setZero();
    return false;
  }
  out.force_eci = out.law.force_eci + pd_step(m, h, out, counters);
  out.torque_body = out.law.torque_body;
  out.force_body_for_allocation = gnc::quat_T(p.follower.u) * out.force_eci;
  held_.force_eci = out.force_eci;
  held_.accel_u = out.law.accel_u;
  return true;
}

gnc::Vec3 KeepMode::pd_step(const gnc::Measurement& m, double h, CycleOutput& out, GncCounters& counters) {
  if (!config_->pd.enabled) {
    return gnc::Vec3::Zero();
  }
  if (!pd_active_) {  // KEEP entry (or a reset): the reference starts at the measured state
    pd_ref_ = gnc::fk::pd_reference_at(m);
    pd_active_ = true;
    ++counters.pd_resets;
  }
  gnc::fk::PdResult r;
  const gnc::Status s = gnc::fk::pd_reference_step(config_->fk, config_->pd.gains, target_, m, h, held_,
                                                   &pd_ref_, &r, &pd_scratch_);
  out.pd.error = r.error;
  out.pd.error_rate = r.error_rate;
  if (s != gnc::Status::kOk) {  // the law failed at the reference: restart it from the next measured state
    pd_active_ = false;
    return gnc::Vec3::Zero();
  }
  out.pd.active = true;
  out.pd.force_eci = r.force;
  return r.force;
}

bool KeepMode::set_rho0(double rho0_m, const gnc::Measurement* latest) {
  if (!std::isfinite(rho0_m) || !(rho0_m > 0.0)) {
    return false;
  }
  gnc::fk::FormationKeepingConfig& fk = config_->fk;
  if (config_->rho0_change_keeps_phase && latest != nullptr &&
      fk.orbit == gnc::fk::OrbitConstraintKind::kProjectedCircularOrbit) {
    // The follower's phase angle on the circle and its rate, from the latest packet (Hill frame).
    const gnc::LeaderKinematics lk = gnc::leader_kinematics_j2(latest->leader_r, latest->leader_v, fk.gravity);
    const gnc::HillFrame hill = gnc::hill_frame(lk);
    const gnc::fk::HillRelative rel = gnc::fk::hill_relative(hill, lk, latest->X, latest->Xd);
    const double r2 = rel.p(1) * rel.p(1) + rel.p(2) * rel.p(2);
    if (!(r2 > 0.0)) {
      return false;
    }
    const double w0 = (rel.p(1) * rel.pd(2) - rel.p(2) * rel.pd(1)) / r2;
    fk.omega0 = w0;
    fk.phase0 = std::atan2(rel.p(2), rel.p(1)) - w0 * latest->t;
    fk.orbit = gnc::fk::OrbitConstraintKind::kThreeAxis;
    phase_hold_ = true;
  }
  rho0_profile_.command(SmoothProfile<1>::Vector(rho0_m), config_->rho0_rate);
  return true;
}

bool KeepMode::set_gains(double alpha, double beta) {
  if (!std::isfinite(alpha) || !std::isfinite(beta) || !(alpha > 0.0) || !(beta > 0.0)) {
    return false;
  }
  for (auto& g : config_->fk.gains) {  // every constraint row, as the scenario files set them
    g.alpha = alpha;
    g.beta = beta;
  }
  return true;
}

bool KeepMode::set_target_offset(const gnc::Vec3& offset_eci) {
  if (!gnc::all_finite(offset_eci)) {
    return false;
  }
  target_profile_.command(offset_eci, config_->target_rate);
  return true;
}

void KeepMode::sample_parameters(double h) {
  const SmoothProfile<1>::Sample r = rho0_profile_.ahead(h);
  config_->fk.rho0 = r.value(0);
  config_->fk.rho0_rate = r.rate(0);
  config_->fk.rho0_accel = r.accel(0);
  const SmoothProfile<3>::Sample t = target_profile_.ahead(h);
  target_ = gnc::fk::TargetOffset{t.value, t.rate, t.accel};
}

void KeepMode::advance_parameters(double dt) {
  rho0_profile_.advance(dt);
  target_profile_.advance(dt);
  if (phase_hold_ && !rho0_profile_.active()) {
    config_->fk.orbit = gnc::fk::OrbitConstraintKind::kProjectedCircularOrbit;  // change complete
    phase_hold_ = false;
  }
}

}  // namespace fsw::executive
