// Quaternion attitude kinematics and Lagrangian dynamics (Cho & Udwadia 2013, Eqs. 18-32,
// after Udwadia & Schutte 2010). u = [u0 u1 u2 u3], u0 scalar.
#pragma once

#include "gnc/common/types.hpp"

namespace fsw::gnc {

Mat34 quat_E1(const Vec4& u);  // Eq. (21), lower three rows of E
Mat4 quat_E(const Vec4& u);    // Eq. (21): E = [u^T; E1]; E E^T = |u|^2 I

// Eq. (42): ECI -> body rotation for unit u (|u|^2 times a rotation otherwise).
Mat3 quat_T(const Vec4& u);
// The symmetric bilinear form B with B(u, u) = T(u); then T' = 2 B(u, u') and
// T'' = 2 B(u', u') + 2 B(u, u'').
Mat3 quat_T_bilinear(const Vec4& u, const Vec4& v);

Vec3 body_rate(const Vec4& u, const Vec4& ud);  // Eq. (20): omega = 2 E1 u'

// M_u = 4 E^T Jhat E (text after Eq. 23), Jhat = diag(J0, J) (Eq. 19).
Mat4 quat_mass_matrix(const Vec4& u, double j0, const Vec3& inertia);
// Exact inverse: E^{-1} = E^T/|u|^2, so M_u^{-1} = E^T Jhat^{-1} E / (4 |u|^4).
Mat4 quat_mass_matrix_inverse(const Vec4& u, double j0, const Vec3& inertia);

// Eq. (27): u'' = -1/2 E1^T J^-1 [omega~] J omega - N(u') u, the torque-free motion with the
// unit-norm constraint of Eq. (25) applied.
Vec4 quat_free_acceleration(const Vec4& u, const Vec4& ud, const Vec3& inertia);

// Eq. (32): physical body torque from the generalised quaternion torque.
Vec3 physical_torque(const Vec4& u, const Vec4& torque_quat);

}  // namespace fsw::gnc
