// Two-thruster allocation (Yoshimura 2018, Eqs. 32-35).
//
// [f1; f2] = [1 1; beta1 beta2]^-1 [m |u|; T_z]  (Eq. 35), i.e.
//   f1 = (T_z - beta2 m|u|) / (beta1 - beta2),  f2 = (beta1 m|u| - T_z) / (beta1 - beta2).
// Both thrusts are >= 0 exactly when beta2 m|u| <= T_z <= beta1 m|u| (for beta1 > 0 > beta2):
// torque_limits() returns that interval, which the start-up handling uses.
// Eq. (33) as printed, R(psi) = [cos sin; -sin cos], would point the thrust at -psi although
// psi_d = atan2(u_yd, u_xd) (Sec. 3.1); the consistent rotation is R(psi) = [cos -sin; sin cos],
// giving u = (f1 + f2)/m [cos psi; sin psi] (thrust_acceleration()).
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"

namespace fsw::gnc::reconfiguration {

struct VehicleParams {
  double mass = 200.0;   // kg (Sec. 4)
  double jz = 60.0;      // kg m^2 (Sec. 4)
  double beta1 = 0.5;    // m, moment arm of thruster 1 (Sec. 4)
  double beta2 = -0.5;   // m, moment arm of thruster 2 (Sec. 4)
};

struct Allocation {
  double f1 = 0.0;  // N, commanded (clipped to >= 0)
  double f2 = 0.0;  // N, commanded (clipped to >= 0)
  double f1_raw = 0.0;  // N, Eq. (35) as solved (may be negative)
  double f2_raw = 0.0;
  bool negative_requested = false;  // Eq. (35) asked for a negative thrust this step
};

// Eq. (35). kSingularMatrix when beta1 == beta2 (no torque authority), kInvalidInput for
// non-finite data or a negative acceleration magnitude.
Status allocate_thrusters(const VehicleParams& v, double accel_magnitude, double torque,
                          Allocation& out);

// Torque interval [lo, hi] deliverable with f1, f2 >= 0 and f1 + f2 = m |u|.
Status torque_limits(const VehicleParams& v, double accel_magnitude, double& lo, double& hi);

// Eqs. (32)-(34) with the corrected rotation: acceleration and torque of the applied thrusts.
Vec2 thrust_acceleration(const VehicleParams& v, double f1, double f2, double psi);
double thrust_torque(const VehicleParams& v, double f1, double f2);

}  // namespace fsw::gnc::reconfiguration
