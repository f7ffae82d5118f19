// Quaternion kinematics and the Lagrangian dynamics of Eq. (27) against the classical rigid
// body: Euler's equations J w' + w x J w = 0 with the rotation kinematics T' = -[w x] T.
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>

#include "gnc/attitude/quaternion.hpp"

namespace {

using fsw::gnc::Mat3;
using fsw::gnc::Vec3;
using fsw::gnc::Vec4;

Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;  // Eq. (28)
  return s;
}

const Vec4 kU = Vec4(0.3, -0.5, 0.7, 0.2).normalized();
const Vec3 kJ(1.88, 1.6, 1.1);

TEST(Quaternion, TIsARotationAndEIsOrthogonal) {
  const Mat3 T = fsw::gnc::quat_T(kU);
  EXPECT_LT((T * T.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(T.determinant(), 1.0, 1e-15);
  const fsw::gnc::Mat4 E = fsw::gnc::quat_E(kU);
  EXPECT_LT((E * E.transpose() - fsw::gnc::Mat4::Identity()).norm(), 1e-15);
  EXPECT_LT((fsw::gnc::quat_E1(kU) * kU).norm(), 1e-16);  // E1 u = 0, used in Eq. (68)
}

TEST(Quaternion, RateConventionMatchesBodyRate) {
  // u' = 1/2 E1^T w (inverse of Eq. 20 for unit u) must give T' = -[w x] T (body rates).
  const Vec3 w(0.01, -0.02, 0.03);
  const Vec4 ud = 0.5 * fsw::gnc::quat_E1(kU).transpose() * w;
  EXPECT_LT((fsw::gnc::body_rate(kU, ud) - w).norm(), 1e-17);
  const Mat3 Td = 2.0 * fsw::gnc::quat_T_bilinear(kU, ud);
  EXPECT_LT((Td + skew(w) * fsw::gnc::quat_T(kU)).norm(), 1e-16);
}

TEST(Quaternion, MassMatrixInverseIsExact) {
  const Vec4 u = 1.01 * kU;  // also off the unit sphere
  const fsw::gnc::Mat4 M = fsw::gnc::quat_mass_matrix(u, 0.7, kJ);
  const fsw::gnc::Mat4 Mi = fsw::gnc::quat_mass_matrix_inverse(u, 0.7, kJ);
  EXPECT_LT((M * Mi - fsw::gnc::Mat4::Identity()).norm(), 1e-14);
}

TEST(Quaternion, GeneralisedTorqueMapsBackToPhysicalTorque) {
  // Virtual work: Gamma . dtheta with dtheta = 2 E1 du gives Gamma_u = 2 E1^T Gamma; Eq. (32)
  // must return Gamma.
  const Vec3 g(0.1, -0.2, 0.05);
  EXPECT_LT((fsw::gnc::physical_torque(kU, 2.0 * fsw::gnc::quat_E1(kU).transpose() * g) - g).norm(),
            1e-16);
}

TEST(Quaternion, Eq27ReproducesEulerRigidBodyMotion) {
  namespace odeint = boost::numeric::odeint;
  using S = std::array<double, 8>;
  using S12 = std::array<double, 12>;
  const Vec3 w0(0.02, -0.01, 0.04);
  const Vec4 ud0 = 0.5 * fsw::gnc::quat_E1(kU).transpose() * w0;
  S q{};
  for (int i = 0; i < 4; ++i) {
    q[static_cast<std::size_t>(i)] = kU(i);
    q[static_cast<std::size_t>(4 + i)] = ud0(i);
  }
  auto lagrange = [](const S& s, S& d, double) {
    const Vec4 u(s[0], s[1], s[2], s[3]), ud(s[4], s[5], s[6], s[7]);
    const Vec4 udd = fsw::gnc::quat_free_acceleration(u, ud, kJ);  // Eq. (27)
    d = {ud(0), ud(1), ud(2), ud(3), udd(0), udd(1), udd(2), udd(3)};
  };
  // Euler: w' = -J^-1 (w x J w), T' = -[w x] T (row-major T in e[3..11]).
  const Mat3 T0 = fsw::gnc::quat_T(kU);
  S12 e{};
  for (int i = 0; i < 3; ++i) {
    e[static_cast<std::size_t>(i)] = w0(i);
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      e[static_cast<std::size_t>(3 + 3 * r + c)] = T0(r, c);
    }
  }
  auto euler = [](const S12& s, S12& d, double) {
    const Vec3 w(s[0], s[1], s[2]);
    const Vec3 wd = -(kJ.cwiseInverse().asDiagonal() * w.cross(kJ.asDiagonal() * w));
    Mat3 T;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        T(r, c) = s[static_cast<std::size_t>(3 + 3 * r + c)];
      }
    }
    const Mat3 Td = -skew(w) * T;
    d[0] = wd.x();
    d[1] = wd.y();
    d[2] = wd.z();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        d[static_cast<std::size_t>(3 + 3 * r + c)] = Td(r, c);
      }
    }
  };
  const double tf = 300.0;
  odeint::integrate_adaptive(odeint::make_controlled(1e-15, 1e-13, odeint::runge_kutta_fehlberg78<S>()),
                             lagrange, q, 0.0, tf, 0.1);
  odeint::integrate_adaptive(odeint::make_controlled(1e-15, 1e-13, odeint::runge_kutta_fehlberg78<S12>()),
                             euler, e, 0.0, tf, 0.1);
  const Vec4 u(q[0], q[1], q[2], q[3]), ud(q[4], q[5], q[6], q[7]);
  Mat3 T_euler;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      T_euler(r, c) = e[static_cast<std::size_t>(3 + 3 * r + c)];
    }
  }
  EXPECT_NEAR(u.squaredNorm(), 1.0, 1e-11);
  EXPECT_LT((fsw::gnc::quat_T(u) - T_euler).norm(), 1e-9);
  EXPECT_LT((fsw::gnc::body_rate(u, ud) - Vec3(e[0], e[1], e[2])).norm(), 1e-11);
}

}  // namespace
