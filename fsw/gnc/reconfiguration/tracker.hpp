// Lyapunov attitude tracker of the reference-acceleration direction (Yoshimura 2018,
// Eqs. 30-31, 37-40), corrected.
//
// With e = psi - psi_d and L = 1/2 e^2 + 1/2 e_dot^2 (Eq. 37),
//   L_dot = e e_dot + e_dot e_ddot = e_dot (e_ddot + e)
// and psi_ddot = omega_z_dot = T_z / J_z (Eqs. 30-31, Omega constant), so
//   L_dot = e_dot (T_z/J_z - psi_d_ddot + e).
// Eq. (38) is printed with (psi_dot - psi_d_dot) where (psi - psi_d) belongs, and Eq. (39)
// accordingly has no angle feedback (T_z/J_z = psi_d_ddot - (1 + K) e_dot would leave any
// constant angle error uncorrected). The correct law is
//   T_z / J_z = psi_d_ddot - k_angle (psi - psi_d) - K_psi (psi_dot - psi_d_dot)
// (the paper's Lyapunov function gives k_angle = 1; a general k_angle > 0 follows from
// L = k_angle e^2 / 2 + e_dot^2 / 2). Then L_dot = -K_psi e_dot^2 <= 0 (Eq. 40 claims "< 0":
// it is only negative semi-definite; LaSalle's principle gives e -> 0, since e_dot = 0 forces
// e = 0). The closed loop is e_ddot + K_psi e_dot + k_angle e = 0.
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/reconfiguration/reference_angle.hpp"

namespace fsw::gnc::reconfiguration {

struct TrackerGains {
  double k_angle = 1.0;  // 1/s^2 (paper: 1)
  double k_rate = 2.0;   // 1/s, K_psi (paper gives no value; 2 = critical damping with k_angle = 1)
};

struct AttitudeState {
  double psi = 0.0;      // rad, leader-fixed frame
  double psi_dot = 0.0;  // rad/s (= omega_z - Omega, Eq. 30)
};

// Corrected Eq. (39): torque T_z in N m for moment of inertia jz (kg m^2).
Status lyapunov_torque(const TrackerGains& gains, double jz, const AttitudeState& state,
                       const ReferenceAngle& ref, double& torque);

}  // namespace fsw::gnc::reconfiguration
