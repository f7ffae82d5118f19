#include "executive/modes/reconfig_mode.hpp"

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/planar_geometry.hpp"
#include "gnc/reconfiguration/replan.hpp"

namespace fsw::executive {

namespace rc = gnc::reconfiguration;

bool ReconfigMode::init(const ReconfigConfig* config) {
  config_ = config;
  plan_ = rc::MinEnergyPlan{};
  plan_epoch_ = 0.0;
  const ReconfigConfig& r = *config_;
  if (!r.enabled) {
    return false;
  }
  // The scenario's plan: the given position at t = 0 on the leader-centred ellipse,
  // Eqs. 61-73 target, Eqs. 56-57 input.
  const rc::ReconfigurationProblem pr = rc::centred_ellipse_problem(r.omega, r.x_i, r.y_i, r.a_final, r.psi_offset);
  return std::isfinite(r.max_thrust) && r.max_thrust > 0.0 &&
         rc::plan_for_times(pr, r.t0, r.tf, plan_) == gnc::Status::kOk;
}

gnc::Status ReconfigMode::replan(const gnc::Measurement& m, double size_m, double duration_s, double lead_s) {
  rc::ReplanResult r;
  const gnc::Status s =
      rc::replan_reconfiguration(config_->omega, m, rc::ReplanRequest{size_m, duration_s, lead_s}, &r);
  if (s == gnc::Status::kOk) {
    plan_ = r.plan;
    plan_epoch_ = r.epoch;
  }
  return s;
}

LawOutcome ReconfigMode::step(const gnc::Measurement& m, CycleOutput& out, GncCounters& counters,
                              ModeCommand& cmd) noexcept {
  const ReconfigConfig& r = *config_;
  ReconfigTelemetry& tel = out.reconfig;
  tel.t = m.t;
  cmd.actuation = Actuation::kDirect;
  cmd.thrust_n.fill(0.0);
  const double tp = m.t - plan_epoch_;  // the plan's clock (0 for the scenario's own plan)
  if (tp >= plan_.tf) {
    return LawOutcome::kComplete;
  }
  rc::PlanarGeometry g;
  if (!rc::flyable_geometry(m.leader_r, m.leader_v, m.u, r.omega, &g)) {
    return LawOutcome::kFailed;
  }
  tel.psi = g.psi;
  tel.psi_dot = gnc::body_rate(m.u, m.ud)(2) - g.omega_leader;  // Eq. (30)
  if (tp < plan_.t0) {
    return LawOutcome::kOk;  // before the manoeuvre: hold (zero thrust)
  }
  if (rc::controller_step(plan_, r.vehicle, r.step, tp, {tel.psi, tel.psi_dot}, tel.law) != gnc::Status::kOk) {
    return LawOutcome::kFailed;
  }
  tel.active = true;
  ++counters.reconfig_steps;
  counters.reconfig_negative += tel.law.allocation.negative_requested ? 1u : 0u;
  counters.reconfig_torque_limited += tel.law.torque_limited ? 1u : 0u;
  double f1 = tel.law.allocation.f1;
  double f2 = tel.law.allocation.f2;
  (void)scale_to_limit(&f1, &f2, counters);
  tel.f1 = f1;
  tel.f2 = f2;
  cmd.thrust_n[interfaces::kReconfigSlotF1] = f1;
  cmd.thrust_n[interfaces::kReconfigSlotF2] = f2;
  out.force_eci = (f1 + f2) * g.bx;
  out.torque_body = gnc::Vec3(0.0, 0.0, rc::thrust_torque(r.vehicle, f1, f2));
  return LawOutcome::kOk;
}

// Above max_thrust both thrusts are scaled by one factor: direction and torque/force ratio kept.
double ReconfigMode::scale_to_limit(double* f1, double* f2, GncCounters& counters) const {
  const double fmax = *f1 > *f2 ? *f1 : *f2;
  if (!(fmax > config_->max_thrust)) {
    return 1.0;
  }
  const double k = config_->max_thrust / fmax;
  *f1 *= k;
  *f2 *= k;
  ++counters.saturations;
  return k;
}

}  // namespace fsw::executive
