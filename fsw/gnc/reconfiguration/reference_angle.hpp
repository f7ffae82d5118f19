// Direction of the reference acceleration and its derivatives (Yoshimura 2018, Sec. 3.1):
// psi_d = atan2(u_yd, u_xd) (printed as arctan(u_yd/u_xd); atan2 keeps the quadrant).
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace fsw::gnc::reconfiguration {

struct ReferenceAngle {
  double psi = 0.0;       // rad, leader-fixed frame
  double psi_dot = 0.0;   // rad/s
  double psi_ddot = 0.0;  // rad/s^2 (feed-forward of Eq. 39)
  double accel = 0.0;     // m/s^2, |u_d| (total thrust / mass, Eq. 35)
};

// kInvalidInput if |u| is not strictly positive (direction undefined) or data non-finite.
Status reference_angle(const InputSample& in, ReferenceAngle& out);

}  // namespace fsw::gnc::reconfiguration
