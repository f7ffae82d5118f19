// The sample-and-hold predictor (gnc/formation_keeping/hold_predictor.hpp) against a fine RK4
// integration of the same accelerations, and the planar geometry of the reconfiguration law
// (gnc/reconfiguration/planar_geometry.hpp) on a constructed attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "gnc/common/angles.hpp"
#include "gnc/formation_keeping/hold_predictor.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/reconfiguration/planar_geometry.hpp"

using fsw::gnc::Vec3;
using fsw::gnc::Vec4;

namespace {

fsw::gnc::Measurement leo_measurement() {
  fsw::gnc::Measurement m;
  m.t = 100.0;
  m.dt = 0.1;
  m.leader_r = Vec3(7.0e6, 0.0, 0.0);
  m.leader_v = Vec3(0.0, 7546.0, 0.0);
  m.X = m.leader_r + Vec3(0.0, 1000.0, 500.0);
  m.Xd = m.leader_v + Vec3(0.5, 0.0, -0.2);
  m.u = Vec4(1.0, 0.0, 0.0, 0.0);
  m.ud = Vec4(0.0, 0.0, 0.0, 3.0e-4);
  return m;
}

// r'' = g(r) + a over h, RK4 with n sub-steps.
void integrate(Vec3* r, Vec3* v, const Vec3& a, double h, int n) {
  const double s = h / n;
  for (int i = 0; i < n; ++i) {
    const Vec3 k1r = *v, k1v = fsw::gnc::gravity_j2(*r) + a;
    const Vec3 k2r = *v + 0.5 * s * k1v, k2v = fsw::gnc::gravity_j2(*r + 0.5 * s * k1r) + a;
    const Vec3 k3r = *v + 0.5 * s * k2v, k3v = fsw::gnc::gravity_j2(*r + 0.5 * s * k2r) + a;
    const Vec3 k4r = *v + s * k3v, k4v = fsw::gnc::gravity_j2(*r + s * k3r) + a;
    *r += s / 6.0 * (k1r + 2.0 * k2r + 2.0 * k3r + k4r);
    *v += s / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
}

}  // namespace

TEST(HoldPredictor, AtZeroOffsetIsTheMeasurement) {
  const fsw::gnc::Measurement m = leo_measurement();
  const auto p = fsw::gnc::fk::predict_hold(m, 0.0, 100.0, {Vec3(1e-3, 0, 0), Vec4(0, 1e-6, 0, 0)});
  EXPECT_EQ(p.leader.r, m.leader_r);
  EXPECT_EQ(p.follower.X, m.X);
  EXPECT_EQ(p.follower.u, m.u);
  EXPECT_EQ(p.follower.ud, m.ud);
}

TEST(HoldPredictor, MidpointStateMatchesTheIntegratedMotionToThirdOrder) {
  const fsw::gnc::Measurement m = leo_measurement();
  const double mass = 100.0;
  const fsw::gnc::fk::HeldCommand held{Vec3(2e-3, -1e-3, 5e-4), Vec4(0.0, 1e-6, -2e-6, 3e-6)};
  const double h = 0.5 * m.dt;
  const auto p = fsw::gnc::fk::predict_hold(m, h, mass, held);
  Vec3 rL = m.leader_r, vL = m.leader_v, X = m.X, Xd = m.Xd;
  integrate(&rL, &vL, Vec3::Zero(), h, 50);
  integrate(&X, &Xd, held.force_eci / mass, h, 50);
  // Taylor to second order: the error is the jerk term, |g'| v h^3 / 6 ~ 1e-6 * 7.5e3 * 2e-5 m.
  EXPECT_LT((p.leader.r - rL).norm(), 1e-6);
  EXPECT_LT((p.follower.X - X).norm(), 1e-6);
  EXPECT_LT((p.leader.v - vL).norm(), 1e-4);
  EXPECT_LT((p.follower.Xd - Xd).norm(), 1e-4);
  // Constant quaternion acceleration: the Taylor step is exact.
  const Vec4 u = m.u + m.ud * h + 0.5 * h * h * held.accel_u;
  EXPECT_LT((p.follower.u - u).norm(), 1e-15);
}

TEST(PlanarGeometry, BodyAxisAngleInTheLeaderFrame) {
  namespace rc = fsw::gnc::reconfiguration;
  const fsw::gnc::Measurement m = leo_measurement();
  const double psi = 0.7;  // body x turned by psi about the orbit normal (z)
  const Vec4 u(std::cos(-0.5 * psi), 0.0, 0.0, std::sin(-0.5 * psi));
  rc::PlanarGeometry g;
  ASSERT_EQ(rc::planar_geometry(m.leader_r, m.leader_v, u, &g), fsw::gnc::Status::kOk);
  EXPECT_NEAR(g.omega_leader, 7546.0 / 7.0e6, 1e-15);
  EXPECT_TRUE(g.planar);
  EXPECT_NEAR(std::fabs(fsw::gnc::wrap_pi(g.psi)), psi, 1e-12);
  EXPECT_TRUE(rc::flyable_geometry(m.leader_r, m.leader_v, u, 7546.0 / 7.0e6, &g));
  EXPECT_FALSE(rc::flyable_geometry(m.leader_r, m.leader_v, u, 1.05 * 7546.0 / 7.0e6, &g));  // rate off by 5 %
  const Vec4 tilted(std::cos(0.02), std::sin(0.02), 0.0, 0.0);  // 2.3 deg about x: not planar
  ASSERT_EQ(rc::planar_geometry(m.leader_r, m.leader_v, tilted, &g), fsw::gnc::Status::kOk);
  EXPECT_FALSE(g.planar);
  EXPECT_EQ(rc::planar_geometry(Vec3::Zero(), m.leader_v, u, &g), fsw::gnc::Status::kInvalidInput);
}
