#include "gnc/reconfiguration/reference_angle.hpp"

#include <cmath>

#include "gnc/common/finite.hpp"

namespace fsw::gnc::reconfiguration {

namespace {
constexpr double kMinAccel = 1e-15;  // m/s^2
}

Status reference_angle(const InputSample& in, ReferenceAngle& out) {
  if (!all_finite(in.u) || !all_finite(in.u_dot) || !all_finite(in.u_ddot)) {
    return Status::kInvalidInput;
  }
  const double d = in.u.squaredNorm();
  const double mag = std::sqrt(d);
  if (!(mag > kMinAccel)) {
    return Status::kInvalidInput;
  }
  const double ux = in.u(0);
  const double uy = in.u(1);
  const double n = ux * in.u_dot(1) - uy * in.u_dot(0);        // d/dt atan2 numerator
  const double n_dot = ux * in.u_ddot(1) - uy * in.u_ddot(0);
  const double d_dot = 2.0 * in.u.dot(in.u_dot);
  out.psi = std::atan2(uy, ux);
  out.psi_dot = n / d;
  out.psi_ddot = (n_dot * d - n * d_dot) / (d * d);
  out.accel = mag;
  return Status::kOk;
}

}  // namespace fsw::gnc::reconfiguration
