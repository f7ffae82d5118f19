#include "gnc/reconfiguration/hcw.hpp"

#include <cmath>

namespace fsw::gnc::reconfiguration {

Mat4 hcw_system_matrix(double omega) {
  Mat4 a = Mat4::Zero();  // Eq. (3)
  a(0, 1) = omega;
  a(1, 0) = 3.0 * omega;
  a(1, 3) = 2.0 * omega;
  a(2, 3) = omega;
  a(3, 1) = -2.0 * omega;
  return a;
}

Mat42 hcw_input_matrix() {
  Mat42 b = Mat42::Zero();  // Eq. (3)
  b(1, 0) = 1.0;
  b(3, 1) = 1.0;
  return b;
}

Mat4 hcw_stm(double omega, double t) {
  const double wt = omega * t;
  const double c = std::cos(wt);
  const double s = std::sin(wt);
  Mat4 phi;  // Eq. (6)
  phi << 4.0 - 3.0 * c, s, 0.0, 2.0 * (1.0 - c),
         3.0 * s, c, 0.0, 2.0 * s,
         6.0 * (s - wt), -2.0 * (1.0 - c), 1.0, 4.0 * s - 3.0 * wt,
         -6.0 * (1.0 - c), -2.0 * s, 0.0, -3.0 + 4.0 * c;
  return phi;
}

Vec4 to_scaled(const Vec4& physical, double omega) {
  return Vec4(omega * physical(0), physical(2), omega * physical(1), physical(3));
}

Vec4 to_physical(const Vec4& scaled, double omega) {
  return Vec4(scaled(0) / omega, scaled(2) / omega, scaled(1), scaled(3));
}

Vec4 hcw_derivative(const Vec4& p, const Vec2& u, double omega) {
  const double w2 = omega * omega;
  // Eq. (3) written for the physical state.
  return Vec4(p(2), p(3), 3.0 * w2 * p(0) + 2.0 * omega * p(3) + u(0), -2.0 * omega * p(2) + u(1));
}

}  // namespace fsw::gnc::reconfiguration
