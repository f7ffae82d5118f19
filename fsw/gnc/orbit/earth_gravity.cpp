#include "gnc/orbit/earth_gravity.hpp"

#include <cmath>

namespace fsw::gnc {

Vec3 gravity_j2(const Vec3& r, const GravityModel& model) {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double zr2 = r.z() * r.z() / r2;  // (Z/r)^2
  // Eq. (15), second term: -(3/2) J2 (GM / r^2) (R/r)^2 [(1-5 Z^2/r^2) X/r, ..., (3-5 Z^2/r^2) Z/r]
  const double k = -1.5 * model.j2 * model.gm * model.radius * model.radius / (r2 * r2 * rn);
  const Vec3 a_two_body = -model.gm / (r2 * rn) * r;
  const Vec3 a_j2(k * (1.0 - 5.0 * zr2) * r.x(), k * (1.0 - 5.0 * zr2) * r.y(),
                  k * (3.0 - 5.0 * zr2) * r.z());
  return a_two_body + a_j2;
}

Mat3 gravity_j2_gradient(const Vec3& r, const GravityModel& model) {
  const double r2 = r.squaredNorm();
  const double rn = std::sqrt(r2);
  const double r5 = r2 * r2 * rn;
  const double r7 = r5 * r2;
  const double r9 = r7 * r2;
  const double z = r.z();
  // Two-body: -GM/r^3 (I - 3 r r^T / r^2)
  Mat3 g = -model.gm / (r2 * rn) * (Mat3::Identity() - 3.0 * r * r.transpose() / r2);
  // J2 written as a_J2 = k [X f, Y f, Z h] with k = -(3/2) J2 GM R^2,
  // f = r^-5 - 5 Z^2 r^-7, h = 3 r^-5 - 5 Z^2 r^-7.
  const double k = -1.5 * model.j2 * model.gm * model.radius * model.radius;
  const double f = 1.0 / r5 - 5.0 * z * z / r7;
  const double h = 3.0 / r5 - 5.0 * z * z / r7;
  // df/dx_j = (-5 r^-7 + 35 Z^2 r^-9) x_j - 10 Z r^-7 delta_jZ ; dh/dx_j likewise with -15.
  const double cf = -5.0 / r7 + 35.0 * z * z / r9;
  const double ch = -15.0 / r7 + 35.0 * z * z / r9;
  Row3 df = cf * r.transpose();
  df(2) += -10.0 * z / r7;
  Row3 dh = ch * r.transpose();
  dh(2) += -10.0 * z / r7;
  Mat3 gj;
  gj.row(0) = r.x() * df;
  gj(0, 0) += f;
  gj.row(1) = r.y() * df;
  gj(1, 1) += f;
  gj.row(2) = z * dh;
  gj(2, 2) += h;
  g += k * gj;
  return g;
}

}  // namespace fsw::gnc
