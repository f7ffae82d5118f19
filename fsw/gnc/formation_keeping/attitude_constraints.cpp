#include "gnc/formation_keeping/attitude_constraints.hpp"

#include <cmath>

#include "gnc/attitude/quaternion.hpp"

namespace fsw::gnc::fk {

AttitudeConstraintRows attitude_constraints(const Vec3& X, const Vec3& Xd, const Vec4& u,
                                            const Vec4& ud, const PointingTarget& target,
                                            const AttitudeGains& gains) {
  const Vec3 xi = target.pos - X;
  const Vec3 xid = target.vel - Xd;
  const Mat3 T = quat_T(u);                                // Eq. (42)
  const Mat3 Td = 2.0 * quat_T_bilinear(u, ud);            // T'
  const Mat3 Tud = quat_T_bilinear(ud, ud);                // T evaluated at u'
  const Vec3 dx = xi;  // [X_t - X; Y_t - Y; Z_t - Z] of Eq. (51)

  AttitudeConstraintRows a;
  a.los_body = T * xi;
  // Eq. (46a)-(46b), (48)
  a.phi << -T.row(1).dot(xi), T.row(0).dot(xi), u.squaredNorm() - 1.0;
  a.phi_dot << -(Td.row(1).dot(xi) + T.row(1).dot(xid)), Td.row(0).dot(xi) + T.row(0).dot(xid),
      2.0 * u.dot(ud);

  // Eq. (50)
  a.A21.row(0) = T.row(1);
  a.A21.row(1) = -T.row(0);
  a.A21.row(2).setZero();

  // Eq. (51): row 1 = -d(T2 xi)/du, row 2 = d(T1 xi)/du, row 3 = 2 u^T.
  a.A22(0, 0) = 2.0 * (u(3) * dx(0) - u(0) * dx(1) - u(1) * dx(2));
  a.A22(0, 1) = 2.0 * (-u(2) * dx(0) + u(1) * dx(1) - u(0) * dx(2));
  a.A22(0, 2) = 2.0 * (-u(1) * dx(0) - u(2) * dx(1) - u(3) * dx(2));
  a.A22(0, 3) = 2.0 * (u(0) * dx(0) + u(3) * dx(1) - u(2) * dx(2));
  a.A22(1, 0) = 2.0 * (u(0) * dx(0) + u(3) * dx(1) - u(2) * dx(2));
  a.A22(1, 1) = 2.0 * (u(1) * dx(0) + u(2) * dx(1) + u(3) * dx(2));
  a.A22(1, 2) = 2.0 * (-u(2) * dx(0) + u(1) * dx(1) - u(0) * dx(2));
  a.A22(1, 3) = 2.0 * (-u(3) * dx(0) + u(0) * dx(1) + u(1) * dx(2));
  a.A22.row(2) = 2.0 * u.transpose();

  // Eq. (52): 2 T_k(u') xi + 2 T_k' xi' + T_k X_t''
  const double r3 = 2.0 * Tud.row(1).dot(xi) + 2.0 * Td.row(1).dot(xid) + T.row(1).dot(target.acc);
  const double r4 = 2.0 * Tud.row(0).dot(xi) + 2.0 * Td.row(0).dot(xid) + T.row(0).dot(target.acc);
  a.b2(0) = r3 - gains.alpha[0] * a.phi_dot(0) - gains.beta[0] * a.phi(0);
  a.b2(1) = -r4 - gains.alpha[1] * a.phi_dot(1) - gains.beta[1] * a.phi(1);
  a.b2(2) = -2.0 * ud.squaredNorm() - gains.alpha[2] * a.phi_dot(2) - gains.beta[2] * a.phi(2);
  return a;
}

double pointing_angle(const Vec3& los_body) {
  return std::atan2(std::hypot(los_body.x(), los_body.y()), los_body.z());
}

}  // namespace fsw::gnc::fk
