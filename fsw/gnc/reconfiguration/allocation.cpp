#include "gnc/reconfiguration/allocation.hpp"

#include <cmath>

#include "gnc/common/finite.hpp"

namespace fsw::gnc::reconfiguration {

Status allocate_thrusters(const VehicleParams& v, double accel, double torque, Allocation& out) {
  if (!all_finite(accel) || !all_finite(torque) || !all_finite(v.beta1) || !all_finite(v.beta2) ||
      !(v.mass > 0.0) || !(accel >= 0.0)) {
    return Status::kInvalidInput;
  }
  const double det = v.beta2 - v.beta1;  // det [1 1; beta1 beta2]
  if (std::fabs(det) < 1e-12) {
    return Status::kSingularMatrix;
  }
  const double total = v.mass * accel;
  out.f1_raw = (v.beta2 * total - torque) / det;  // Eq. (35)
  out.f2_raw = (torque - v.beta1 * total) / det;  // Eq. (35)
  out.negative_requested = out.f1_raw < 0.0 || out.f2_raw < 0.0;
  out.f1 = out.f1_raw < 0.0 ? 0.0 : out.f1_raw;
  out.f2 = out.f2_raw < 0.0 ? 0.0 : out.f2_raw;
  return Status::kOk;
}

Status torque_limits(const VehicleParams& v, double accel, double& lo, double& hi) {
  if (!all_finite(accel) || !(accel >= 0.0) || !(v.mass > 0.0)) {
    return Status::kInvalidInput;
  }
  const double total = v.mass * accel;
  const double a = v.beta1 * total;  // all thrust on thruster 1
  const double b = v.beta2 * total;  // all thrust on thruster 2
  lo = a < b ? a : b;
  hi = a < b ? b : a;
  return Status::kOk;
}

Vec2 thrust_acceleration(const VehicleParams& v, double f1, double f2, double psi) {
  const double a = (f1 + f2) / v.mass;  // Eq. (32), corrected R(psi) of Eq. (33)
  return Vec2(a * std::cos(psi), a * std::sin(psi));
}

double thrust_torque(const VehicleParams& v, double f1, double f2) {
  return f1 * v.beta1 + f2 * v.beta2;  // Eq. (34)
}

}  // namespace fsw::gnc::reconfiguration
