#include "gnc/reconfiguration/tracker.hpp"

#include <cmath>
#include <numbers>

#include "gnc/common/finite.hpp"

namespace fsw::gnc::reconfiguration {

Status lyapunov_torque(const TrackerGains& g, double jz, const AttitudeState& s,
                       const ReferenceAngle& ref, double& torque) {
  if (!all_finite(s.psi) || !all_finite(s.psi_dot) || !all_finite(ref.psi) ||
      !all_finite(ref.psi_dot) || !all_finite(ref.psi_ddot) || !(jz > 0.0) ||
      !(g.k_angle > 0.0) || !(g.k_rate > 0.0)) {
    return Status::kInvalidInput;
  }
  const double e = std::remainder(s.psi - ref.psi, 2.0 * std::numbers::pi);  // shortest way
  const double e_dot = s.psi_dot - ref.psi_dot;
  torque = jz * (ref.psi_ddot - g.k_angle * e - g.k_rate * e_dot);  // Eq. (39), corrected
  return Status::kOk;
}

}  // namespace fsw::gnc::reconfiguration
