// In-plane Hill-Clohessy-Wiltshire model of the follower relative to a leader on a circular
// orbit of rate Omega (Yoshimura 2018, Eqs. 3-6).
//
// State convention (Eq. 3): the "scaled" state x = [Omega*x, xdot, Omega*y, ydot], every
// component in m/s. x is radial (away from the Earth), y along-track. The "physical" state used
// by the simulation is p = [x, y, xdot, ydot] (m, m, m/s, m/s).
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"

namespace fsw::gnc::reconfiguration {

using Mat42 = Mat<4, 2>;
using Mat24 = Mat<2, 4>;

// Eq. (3): system matrix A of the scaled state.
Mat4 hcw_system_matrix(double omega);

// Eq. (3): input matrix B (accelerations u_x, u_y enter xdot and ydot).
Mat42 hcw_input_matrix();

// Eq. (6): state transition matrix Phi(t) of the scaled state. Checked against expm(A t) in
// tests/reconfiguration/test_hcw_modal.cpp (agreement to 1e-14): Eq. (6) is printed correctly.
Mat4 hcw_stm(double omega, double t);

// Physical <-> scaled state conversions (Eq. 3 note: x and y are multiplied by Omega).
Vec4 to_scaled(const Vec4& physical, double omega);
Vec4 to_physical(const Vec4& scaled, double omega);

// Time derivative of the physical state under the HCW model (Eq. 3) with acceleration u.
Vec4 hcw_derivative(const Vec4& physical, const Vec2& u, double omega);

}  // namespace fsw::gnc::reconfiguration
