#include "gnc/reconfiguration/controller_step.hpp"

namespace fsw::gnc::reconfiguration {

Status controller_step(const MinEnergyPlan& plan, const VehicleParams& vehicle,
                       const StepConfig& config, double t, const AttitudeState& attitude,
                       StepOutput& out) {
  Status st = evaluate_input(plan, t, out.input);  // Eqs. (56)-(57)
  if (st != Status::kOk) {
    return st;
  }
  st = reference_angle(out.input, out.reference);
  if (st != Status::kOk) {
    return st;
  }
  st = lyapunov_torque(config.gains, vehicle.jz, attitude, out.reference, out.torque_request);
  if (st != Status::kOk) {
    return st;
  }
  out.torque = out.torque_request;
  out.torque_limited = false;
  if (config.limit_torque) {
    double lo = 0.0;
    double hi = 0.0;
    st = torque_limits(vehicle, out.reference.accel, lo, hi);
    if (st != Status::kOk) {
      return st;
    }
    lo *= config.torque_margin;
    hi *= config.torque_margin;
    if (out.torque < lo) {
      out.torque = lo;
      out.torque_limited = true;
    } else if (out.torque > hi) {
      out.torque = hi;
      out.torque_limited = true;
    }
  }
  return allocate_thrusters(vehicle, out.reference.accel, out.torque, out.allocation);  // Eq. (35)
}

}  // namespace fsw::gnc::reconfiguration
