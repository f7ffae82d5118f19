#include "gnc/attitude/quaternion.hpp"

namespace fsw::gnc {

Mat34 quat_E1(const Vec4& u) {
  Mat34 e1;
  e1 << -u(1), u(0), u(3), -u(2),
        -u(2), -u(3), u(0), u(1),
        -u(3), u(2), -u(1), u(0);
  return e1;
}

Mat4 quat_E(const Vec4& u) {
  Mat4 e;
  e.row(0) = u.transpose();
  e.bottomRows<3>() = quat_E1(u);
  return e;
}

Mat3 quat_T_bilinear(const Vec4& u, const Vec4& v) {
  // Each entry of Eq. (42) is a quadratic form u^T Q u; this is u^T Q v with Q symmetric.
  Mat3 t;
  t(0, 0) = u(0) * v(0) + u(1) * v(1) - u(2) * v(2) - u(3) * v(3);
  t(0, 1) = u(1) * v(2) + u(2) * v(1) + u(0) * v(3) + u(3) * v(0);
  t(0, 2) = u(1) * v(3) + u(3) * v(1) - u(0) * v(2) - u(2) * v(0);
  t(1, 0) = u(1) * v(2) + u(2) * v(1) - u(0) * v(3) - u(3) * v(0);
  t(1, 1) = u(0) * v(0) - u(1) * v(1) + u(2) * v(2) - u(3) * v(3);
  t(1, 2) = u(2) * v(3) + u(3) * v(2) + u(0) * v(1) + u(1) * v(0);
  t(2, 0) = u(1) * v(3) + u(3) * v(1) + u(0) * v(2) + u(2) * v(0);
  t(2, 1) = u(2) * v(3) + u(3) * v(2) - u(0) * v(1) - u(1) * v(0);
  t(2, 2) = u(0) * v(0) - u(1) * v(1) - u(2) * v(2) + u(3) * v(3);
  return t;
}

Mat3 quat_T(const Vec4& u) { return quat_T_bilinear(u, u); }  // Eq. (42)

Vec3 body_rate(const Vec4& u, const Vec4& ud) { return 2.0 * quat_E1(u) * ud; }  // Eq. (20)

Mat4 quat_mass_matrix(const Vec4& u, double j0, const Vec3& inertia) {
  const Mat4 e = quat_E(u);
  const Vec4 jhat(j0, inertia.x(), inertia.y(), inertia.z());
  return 4.0 * e.transpose() * jhat.asDiagonal() * e;
}

Mat4 quat_mass_matrix_inverse(const Vec4& u, double j0, const Vec3& inertia) {
  const Mat4 e = quat_E(u);
  const Vec4 jhat_inv(1.0 / j0, 1.0 / inertia.x(), 1.0 / inertia.y(), 1.0 / inertia.z());
  const double n2 = u.squaredNorm();
  return e.transpose() * jhat_inv.asDiagonal() * e / (4.0 * n2 * n2);
}

Vec4 quat_free_acceleration(const Vec4& u, const Vec4& ud, const Vec3& inertia) {
  const Mat34 e1 = quat_E1(u);
  const Vec3 w = 2.0 * e1 * ud;                                  // Eq. (20)
  const Vec3 jw = inertia.asDiagonal() * w;
  const Vec3 gyro = inertia.cwiseInverse().asDiagonal() * w.cross(jw);  // J^-1 [w~] J w, Eq. (28)
  return -0.5 * e1.transpose() * gyro - ud.squaredNorm() * u;   // Eq. (27)
}

Vec3 physical_torque(const Vec4& u, const Vec4& torque_quat) {
  return 0.5 * quat_E1(u) * torque_quat;  // Eq. (32)
}

}  // namespace fsw::gnc
