// Modal variables of the in-plane HCW motion (Yoshimura 2018, Eqs. 16-29).
//
// xi = P x with x the scaled state of Eq. (3) and P from Eq. (22). Inverting the eigenvector
// matrix of Eq. (22) gives
//   xi1 = -3 (Omega x) - 2 ydot      (Eq. 23 is printed "-3 Omega x - 2 y": misprint, the
//                                      second term is the velocity ydot; with y the row would
//                                      not even be dimensionally consistent with xi2 = xdot)
//   xi2 = xdot                        (Eq. 24, correct)
//   xi3 = 2 xdot - Omega y            (Eq. 25, correct)
//   xi4 = 2 (Omega x) + ydot          (Eq. 26, correct)
// Eq. (27) is printed "xi_dot = P A P^-1 + P B u": the modal state is missing from the first
// term; it reads xi_dot = P A P^-1 xi + P B u. Eqs. (28) and (29) are correct (checked
// numerically in tests/reconfiguration/test_hcw_modal.cpp). The text below Eq. (26) says the
// initial value of "-Omega xi3" equals d; dimensionally it is -xi3/Omega = y - 2 xdot/Omega = d.
#pragma once

#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/hcw.hpp"

namespace fsw::gnc::reconfiguration {

// Eqs. (22)-(26) (with the Eq. 23 correction above).
Mat4 modal_transform();
// P^-1 = [-e4' e3' -e1 -3 Omega e2] (Eq. 22), independent of Omega.
Mat4 modal_transform_inverse();
// Eq. (28): P A P^-1.
Mat4 modal_system_matrix(double omega);
// Eq. (28): P B.
Mat42 modal_input_matrix();
// Eq. (29): P Phi(t) P^-1.
Mat4 modal_stm(double omega, double t);

inline Vec4 to_modal(const Vec4& scaled) { return modal_transform() * scaled; }
inline Vec4 from_modal(const Vec4& xi) { return modal_transform_inverse() * xi; }

}  // namespace fsw::gnc::reconfiguration
