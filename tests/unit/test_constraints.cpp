// The constraint rows A q'' = b of Eqs. (41) and (50)-(52) against central second differences
// of phi_j(t) along arbitrary smooth (polynomial) trajectories: with zero Baumgarte gains,
// phi_j'' must equal A_j q'' - b_j, and phi_j' must match the first difference.
#include <gtest/gtest.h>

#include <cmath>

#include "gnc/formation_keeping/attitude_constraints.hpp"
#include "gnc/formation_keeping/orbit_constraints.hpp"

namespace {

using fsw::gnc::Vec3;
using fsw::gnc::Vec4;
namespace fk = fsw::gnc::fk;

struct Poly3 {  // p(t) = p0 + p1 t + p2 t^2/2 + p3 t^3/6
  Vec3 p0, p1, p2, p3;
  Vec3 at(double t) const { return p0 + p1 * t + p2 * t * t / 2 + p3 * t * t * t / 6; }
  Vec3 d1(double t) const { return p1 + p2 * t + p3 * t * t / 2; }
  Vec3 d2(double t) const { return p2 + p3 * t; }
};

const Poly3 kLeader{Vec3(6.2e6, 3.6e6, 0.9e6), Vec3(-1200.0, 1500.0, 7200.0), Vec3(-6.0, -3.5, -0.9),
                    Vec3(0.004, -0.006, -0.02)};
const Poly3 kFollower{Vec3(6.2e6 + 800.0, 3.6e6 - 1500.0, 0.9e6 + 1200.0), Vec3(-1199.0, 1501.0, 7202.0),
                      Vec3(-6.01, -3.49, -0.91), Vec3(0.0041, -0.0059, -0.021)};

fsw::gnc::LeaderKinematics leader_at(double t) {
  return {kLeader.at(t), kLeader.d1(t), kLeader.d2(t), kLeader.p3};
}

// Central differences with one Richardson step (error O(h^4)).
template <typename F>
void check_second_derivative(F phi_rows, int n, double h) {
  const auto c = phi_rows(0.0);
  const auto p = phi_rows(h);
  const auto m = phi_rows(-h);
  const auto p2 = phi_rows(0.5 * h);
  const auto m2 = phi_rows(-0.5 * h);
  for (int j = 0; j < n; ++j) {
    const double d1h = (p.phi(j) - m.phi(j)) / (2 * h);
    const double d1h2 = (p2.phi(j) - m2.phi(j)) / h;
    const double d2h = (p.phi(j) - 2 * c.phi(j) + m.phi(j)) / (h * h);
    const double d2h2 = (p2.phi(j) - 2 * c.phi(j) + m2.phi(j)) / (0.25 * h * h);
    const double num_d1 = (4 * d1h2 - d1h) / 3;
    const double num_d2 = (4 * d2h2 - d2h) / 3;
    const double scale = std::abs(c.phi(j)) + std::abs(num_d1) + std::abs(num_d2) + 1e-12;
    EXPECT_NEAR(c.phi_dot(j), num_d1, 1e-7 * scale) << "phi_dot row " << j;
    EXPECT_NEAR(c.acc(j), num_d2, 2e-5 * scale) << "phi_ddot row " << j;
  }
}

// phi, phi' and A q'' - b of the orbit rows along the follower's trajectory, for a radius
// profile radius_at(t) (constant for the paper's constraints).
template <int S>
struct OrbitRows {
  fsw::gnc::Vec<S> phi, phi_dot, acc;
};

template <typename Radius>
auto pco_rows(Radius radius_at) {
  return [radius_at](double t) {
    const fk::OrbitGains zero{{0, 0, 0}, {0, 0, 0}};
    const auto lk = leader_at(t);
    const auto hill = fsw::gnc::hill_frame(lk);
    const auto rel = fk::hill_relative(hill, lk, kFollower.at(t), kFollower.d1(t));
    const auto o = fk::pco_constraints(hill, rel, radius_at(t), zero);
    return OrbitRows<2>{o.phi, o.phi_dot, o.A11 * kFollower.d2(t) - o.b1};
  };
}

template <typename Radius>
auto three_axis_rows(Radius radius_at) {
  return [radius_at](double t) {
    const fk::OrbitGains zero{{0, 0, 0}, {0, 0, 0}};
    const auto lk = leader_at(t);
    const auto hill = fsw::gnc::hill_frame(lk);
    const auto rel = fk::hill_relative(hill, lk, kFollower.at(t), kFollower.d1(t));
    const auto o = fk::three_axis_constraints(hill, rel, t, radius_at(t), 1.03e-3, 0.3, zero);
    return OrbitRows<3>{o.phi, o.phi_dot, o.A11 * kFollower.d2(t) - o.b1};
  };
}

fk::RadiusProfile constant_radius(double) { return {2000.0}; }

TEST(OrbitConstraints, PcoRowsAreTheSecondDerivativeOfEq36) {
  check_second_derivative(pco_rows(constant_radius), 2, 0.5);
}

TEST(OrbitConstraints, ThreeAxisRowsAreTheSecondDerivativeOfTheirConstraints) {
  check_second_derivative(three_axis_rows(constant_radius), 3, 0.5);
}

// A commanded radius change: rho0(t) with its rates (orbit_constraints.hpp). The radius is a
// cubic about the follower's own initial radius, so phi stays small and the rate terms
// (2 r r' ~ 1e5, 2 (r'^2 + r r'') ~ 3e3) dominate the scale the tolerance is taken from.
struct RadiusCubic {
  double r0, r1, r2, r3;
  fk::RadiusProfile at(double t) const {
    return {r0 + r1 * t + r2 * t * t / 2 + r3 * t * t * t / 6, r1 + r2 * t + r3 * t * t / 2, r2 + r3 * t};
  }
};

RadiusCubic radius_about_follower() {
  const auto lk = leader_at(0.0);
  const auto hill = fsw::gnc::hill_frame(lk);
  const auto rel = fk::hill_relative(hill, lk, kFollower.at(0), kFollower.d1(0));
  return {std::hypot(rel.p(1), rel.p(2)) + 3.0, 25.0, 0.6, -0.01};
}

TEST(OrbitConstraints, PcoRowsWithAChangingRadiusAreTheSecondDerivative) {
  const RadiusCubic radius = radius_about_follower();
  check_second_derivative(pco_rows([radius](double t) { return radius.at(t); }), 2, 0.5);
  const fk::OrbitGains zero{{0, 0, 0}, {0, 0, 0}};
  // The feed-forward is what makes it pass: with the rates dropped, phi'' is off by
  // 2 (r'^2 + r r'') in row 0.
  const auto lk = leader_at(0.0);
  const auto hill = fsw::gnc::hill_frame(lk);
  const auto rel = fk::hill_relative(hill, lk, kFollower.at(0), kFollower.d1(0));
  const fk::RadiusProfile r = radius.at(0.0);
  const auto with = fk::pco_constraints(hill, rel, r, zero);
  const auto without = fk::pco_constraints(hill, rel, {r.rho0}, zero);
  EXPECT_NEAR(with.b1(0) - without.b1(0), 2.0 * (r.rate * r.rate + r.rho0 * r.accel), 1e-9 * std::abs(with.b1(0)));
  EXPECT_GT(std::abs(with.b1(0) - without.b1(0)), 1e3);
}

TEST(OrbitConstraints, ThreeAxisRowsWithAChangingRadiusAreTheSecondDerivative) {
  const RadiusCubic radius = radius_about_follower();
  check_second_derivative(three_axis_rows([radius](double t) { return radius.at(t); }), 3, 0.5);
}

TEST(OrbitConstraints, BaumgarteTermsEnterB1AsEq8) {
  const auto lk = leader_at(0.0);
  const auto hill = fsw::gnc::hill_frame(lk);
  const auto rel = fk::hill_relative(hill, lk, kFollower.at(0), kFollower.d1(0));
  const auto o0 = fk::pco_constraints(hill, rel, {2000.0}, {{0, 0, 0}, {0, 0, 0}});
  const auto o1 = fk::pco_constraints(hill, rel, {2000.0}, {{0.1, 0.2, 0}, {0.3, 0.4, 0}});
  EXPECT_DOUBLE_EQ(o1.b1(0), o0.b1(0) - 0.1 * o0.phi_dot(0) - 0.3 * o0.phi(0));
  EXPECT_DOUBLE_EQ(o1.b1(1), o0.b1(1) - 0.2 * o0.phi_dot(1) - 0.4 * o0.phi(1));
}

TEST(AttitudeConstraints, RowsAreTheSecondDerivativeOfEqs45And47) {
  const Vec4 u0(0.3, -0.5, 0.7, 0.25), ud0(0.01, 0.02, -0.015, 0.005), udd0(1e-3, -2e-3, 5e-4, 1e-3);
  const Poly3 target{Vec3(6.2e6, 3.6e6, 0.9e6), Vec3(-1200.0, 1500.0, 7200.0), Vec3(-6.0, -3.5, -0.9),
                     Vec3(0, 0, 0)};
  const fk::AttitudeGains zero{{0, 0, 0}, {0, 0, 0}};
  struct Rows {
    Vec3 phi, phi_dot, acc;
  };
  auto rows = [&](double t) {
    const Vec4 u = u0 + ud0 * t + 0.5 * udd0 * t * t;
    const Vec4 ud = ud0 + udd0 * t;
    const fk::PointingTarget tg{target.at(t), target.d1(t), target.d2(t)};
    const auto a = fk::attitude_constraints(kFollower.at(t), kFollower.d1(t), u, ud, tg, zero);
    return Rows{a.phi, a.phi_dot, a.A21 * kFollower.d2(t) + a.A22 * udd0 - a.b2};
  };
  check_second_derivative(rows, 3, 0.05);
}

TEST(AttitudeConstraints, PointingAngle) {
  EXPECT_NEAR(fk::pointing_angle(Vec3(0, 0, 5)), 0.0, 1e-16);
  EXPECT_NEAR(fk::pointing_angle(Vec3(1, 0, 1)), M_PI / 4, 1e-15);
  EXPECT_NEAR(fk::pointing_angle(Vec3(0, 2, 0)), M_PI / 2, 1e-15);
}

}  // namespace
