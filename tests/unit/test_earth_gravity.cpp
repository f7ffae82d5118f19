// Eq. (15) against an independent truth: the gradient of the J2 geopotential
// U = GM/r [1 - J2 (R/r)^2 (3 sin^2(lat) - 1)/2], and the hand-derived gradient of Eq. (15)
// against central differences.
#include <gtest/gtest.h>

#include <cmath>

#include "gnc/orbit/earth_gravity.hpp"

namespace {

using fsw::gnc::Vec3;

double potential(const Vec3& r) {
  const fsw::gnc::GravityModel g;
  const double rn = r.norm();
  const double s = r.z() / rn;
  return g.gm / rn * (1.0 - g.j2 * (g.radius / rn) * (g.radius / rn) * 0.5 * (3.0 * s * s - 1.0));
}

TEST(EarthGravity, MatchesGradientOfJ2Potential) {
  for (const Vec3& r : {Vec3(7.1e6, 0.3e6, 1.2e6), Vec3(-2e6, 5e6, 4.5e6), Vec3(1e5, -2e5, -7.0e6)}) {
    const Vec3 a = fsw::gnc::gravity_j2(r);
    const double h = 0.5;  // m; central difference error ~ h^2 U''' / 6 ~ 1e-12 m/s^2
    for (int i = 0; i < 3; ++i) {
      Vec3 dp = r, dm = r;
      dp(i) += h;
      dm(i) -= h;
      const double grad = (potential(dp) - potential(dm)) / (2.0 * h);
      EXPECT_NEAR(a(i), grad, 2e-8) << "component " << i;  // rounding of U ~ 6e7 * 1e-16 / h
    }
  }
}

TEST(EarthGravity, J2TermHasThePaperMagnitude) {
  // At the equator the J2 acceleration is radial, magnitude 3/2 J2 GM R^2 / r^4.
  const fsw::gnc::GravityModel g;
  const Vec3 r(7.1781363e6, 0.0, 0.0);
  fsw::gnc::GravityModel no_j2;
  no_j2.j2 = 0.0;
  const Vec3 aj2 = fsw::gnc::gravity_j2(r) - fsw::gnc::gravity_j2(r, no_j2);
  EXPECT_NEAR(aj2.x(), -1.5 * g.j2 * g.gm * g.radius * g.radius / std::pow(r.x(), 4), 1e-15);
  EXPECT_NEAR(aj2.y(), 0.0, 1e-18);
  EXPECT_NEAR(aj2.z(), 0.0, 1e-18);
}

TEST(EarthGravity, GradientMatchesCentralDifferences) {
  for (const Vec3& r : {Vec3(7.1e6, 0.3e6, 1.2e6), Vec3(-2e6, 5e6, 4.5e6), Vec3(3e6, -2e6, -6.0e6)}) {
    const fsw::gnc::Mat3 G = fsw::gnc::gravity_j2_gradient(r);
    const double h = 10.0;
    for (int j = 0; j < 3; ++j) {
      Vec3 dp = r, dm = r;
      dp(j) += h;
      dm(j) -= h;
      const Vec3 col = (fsw::gnc::gravity_j2(dp) - fsw::gnc::gravity_j2(dm)) / (2.0 * h);
      EXPECT_LT((G.col(j) - col).norm(), 1e-9 * G.norm()) << "column " << j;
    }
    EXPECT_LT((G - G.transpose()).norm(), 1e-15 * G.norm());  // a gradient of a potential
  }
}

}  // namespace
