#include "gnc/reconfiguration/modal.hpp"

#include <cmath>

namespace fsw::gnc::reconfiguration {

Mat4 modal_transform() {
  Mat4 p;  // Eqs. (23)-(26), Eq. (23) corrected (ydot, not y)
  p << -3.0, 0.0, 0.0, -2.0,
        0.0, 1.0, 0.0, 0.0,
        0.0, 2.0, -1.0, 0.0,
        2.0, 0.0, 0.0, 1.0;
  return p;
}

Mat4 modal_transform_inverse() {
  // Columns -e4' = [1 0 0 -2], e3' = [0 1 2 0], -e1 = [0 0 -1 0], -3 Omega e2 = [2 0 0 -3]
  // (Eqs. 16-20, alpha = 0).
  Mat4 m;
  m << 1.0, 0.0, 0.0, 2.0,
       0.0, 1.0, 0.0, 0.0,
       0.0, 2.0, -1.0, 0.0,
      -2.0, 0.0, 0.0, -3.0;
  return m;
}

Mat4 modal_system_matrix(double omega) {
  Mat4 a = Mat4::Zero();  // Eq. (28)
  a(0, 1) = omega;
  a(1, 0) = -omega;
  a(2, 3) = 3.0 * omega;
  return a;
}

Mat42 modal_input_matrix() {
  Mat42 b;  // Eq. (28)
  b << 0.0, -2.0,
       1.0, 0.0,
       2.0, 0.0,
       0.0, 1.0;
  return b;
}

Mat4 modal_stm(double omega, double t) {
  const double c = std::cos(omega * t);
  const double s = std::sin(omega * t);
  Mat4 phi;  // Eq. (29)
  phi << c, s, 0.0, 0.0,
        -s, c, 0.0, 0.0,
         0.0, 0.0, 1.0, 3.0 * omega * t,
         0.0, 0.0, 0.0, 1.0;
  return phi;
}

}  // namespace fsw::gnc::reconfiguration
