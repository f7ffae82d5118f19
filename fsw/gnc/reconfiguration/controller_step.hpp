// One control step of the two-thruster reconfiguration: reference input (Eqs. 56-57), its
// direction (Sec. 3.1), the Lyapunov tracker (corrected Eq. 39) and the allocation (Eq. 35).
//
// Start-up handling: at t0 the attitude rate generally differs from the reference rate
// (e.g. an inertially fixed satellite, omega_z = 0, while psi_d_dot + Omega != 0). The
// unconstrained tracker then asks for a torque far above what two thrusts summing to m|u|
// can produce, so Eq. (35) would ask for a negative thrust. With limit_torque set, the
// commanded torque is clamped to margin * [beta2 m|u|, beta1 m|u|] (allocation.hpp), which
// keeps f1, f2 >= 0 by construction; the clamp is active only during the transient. The
// saturated PD loop e_ddot = sat(-k_angle e - K_psi e_dot) is globally asymptotically stable.
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/reconfiguration/allocation.hpp"
#include "gnc/reconfiguration/min_energy.hpp"
#include "gnc/reconfiguration/reference_angle.hpp"
#include "gnc/reconfiguration/tracker.hpp"

namespace fsw::gnc::reconfiguration {

struct StepConfig {
  TrackerGains gains{};
  bool limit_torque = true;    // start-up handling (see above)
  double torque_margin = 0.95; // fraction of the feasible torque interval used
};

struct StepOutput {
  InputSample input{};
  ReferenceAngle reference{};
  double torque_request = 0.0;  // N m, corrected Eq. (39)
  double torque = 0.0;          // N m, after the start-up clamp
  bool torque_limited = false;
  Allocation allocation{};
};

Status controller_step(const MinEnergyPlan& plan, const VehicleParams& vehicle,
                       const StepConfig& config, double t, const AttitudeState& attitude,
                       StepOutput& out);

}  // namespace fsw::gnc::reconfiguration
