// The Hill frame of Eq. (16) and its exact derivatives, checked against central differences of
// R(t) along a J2 leader orbit integrated to 1e-14.
#include <gtest/gtest.h>

#include <array>
#include <boost/numeric/odeint.hpp>

#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace {

using fsw::gnc::Mat3;
using fsw::gnc::Vec3;
using State = std::array<double, 6>;

State propagate(State x, double dt) {
  namespace odeint = boost::numeric::odeint;
  auto rhs = [](const State& s, State& d, double) {
    const Vec3 a = fsw::gnc::gravity_j2(Vec3(s[0], s[1], s[2]));
    d = {s[3], s[4], s[5], a.x(), a.y(), a.z()};
  };
  odeint::integrate_adaptive(odeint::make_controlled(1e-16, 1e-14, odeint::runge_kutta_fehlberg78<State>()),
                             rhs, x, 0.0, dt, dt / 4.0);
  return x;
}

fsw::gnc::HillFrame frame_of(const State& s) {
  return fsw::gnc::hill_frame(
      fsw::gnc::leader_kinematics_j2(Vec3(s[0], s[1], s[2]), Vec3(s[3], s[4], s[5])));
}

TEST(HillFrame, DerivativesMatchCentralDifferencesAlongJ2Orbit) {
  // Inclined, slightly eccentric leader so that every term of R' and R'' is exercised.
  const State x0 = {6.2e6, 3.6e6, 0.9e6, -1200.0, 1500.0, 7200.0};
  // Central differences at h and h/2 combined by one Richardson step: error O(h^4 n^5).
  const double h = 2.0;
  const fsw::gnc::HillFrame f0 = frame_of(x0);
  const fsw::gnc::HillFrame fp = frame_of(propagate(x0, h));
  const fsw::gnc::HillFrame fm = frame_of(propagate(x0, -h));
  const fsw::gnc::HillFrame fp2 = frame_of(propagate(x0, h / 2));
  const fsw::gnc::HillFrame fm2 = frame_of(propagate(x0, -h / 2));
  EXPECT_LT((f0.R * f0.R.transpose() - Mat3::Identity()).norm(), 1e-15);
  EXPECT_NEAR(f0.R.determinant(), 1.0, 1e-15);
  const Mat3 rd_num = (4.0 * (fp2.R - fm2.R) / h - (fp.R - fm.R) / (2.0 * h)) / 3.0;
  const Mat3 rdd_num =
      (4.0 * (fp2.R - 2.0 * f0.R + fm2.R) / (h * h / 4) - (fp.R - 2.0 * f0.R + fm.R) / (h * h)) / 3.0;
  const double rld_num = (4.0 * (fp2.rL - fm2.rL) / h - (fp.rL - fm.rL) / (2.0 * h)) / 3.0;
  const double rldd_num = (4.0 * (fp2.rL - 2.0 * f0.rL + fm2.rL) / (h * h / 4) -
                           (fp.rL - 2.0 * f0.rL + fm.rL) / (h * h)) / 3.0;
  EXPECT_LT((f0.Rd - rd_num).norm(), 1e-7 * f0.Rd.norm());
  EXPECT_LT((f0.Rdd - rdd_num).norm(), 1e-5 * f0.Rdd.norm());
  // The J2-induced rotation of the orbit plane (R3') is seen too: compare it alone.
  EXPECT_LT((f0.Rd.row(2) - rd_num.row(2)).norm(), 1e-4 * f0.Rd.row(2).norm());
  EXPECT_GT(f0.Rd.row(2).norm(), 1e-8);  // nonzero only because of J2
  EXPECT_NEAR(f0.rLd, rld_num, 1e-9 * std::abs(f0.rLd));
  EXPECT_NEAR(f0.rLdd, rldd_num, 1e-6 * std::abs(f0.rLdd));
}

TEST(HillFrame, HillEciRoundTrip) {
  const State x0 = {6.2e6, 3.6e6, 0.9e6, -1200.0, 1500.0, 7200.0};
  const fsw::gnc::HillFrame f = frame_of(x0);
  const Vec3 x(12.0, 2000.0, -30.0), xd(1.0, -0.5, 2.0);
  Vec3 X, Xd, x2, xd2;
  fsw::gnc::hill_to_eci(f, x, xd, &X, &Xd);
  fsw::gnc::eci_to_hill(f, X, Xd, &x2, &xd2);
  EXPECT_LT((x2 - x).norm(), 1e-8);
  EXPECT_LT((xd2 - xd).norm(), 1e-11);
  // The leader itself sits at the Hill origin with zero Hill velocity.
  fsw::gnc::eci_to_hill(f, Vec3(x0[0], x0[1], x0[2]), Vec3(x0[3], x0[4], x0[5]), &x2, &xd2);
  EXPECT_LT(x2.norm(), 1e-8);
  EXPECT_LT(xd2.norm(), 1e-11);
}

}  // namespace
