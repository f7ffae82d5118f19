// SmoothProfile (fsw/executive/parameter_profile.hpp): the quintic that carries a commanded
// rho0 or target change. Checked against its closed-form properties: the rest-to-rest duration
// 1.875 D / v_max, the peak rate, the end state, that rate and acceleration are the derivatives
// of the value (central differences), and continuity when a new goal arrives mid-change.
#include <gtest/gtest.h>

#include <cmath>

#include "executive/parameter_profile.hpp"

namespace {

using P1 = fsw::executive::SmoothProfile<1>;
using P3 = fsw::executive::SmoothProfile<3>;

TEST(SmoothProfile, RestToRestTakesTheMinimumTimeForItsPeakRate) {
  P1 p;
  p.reset(P1::Vector(2000.0));
  p.command(P1::Vector(1500.0), 0.2);
  // Peak of 30 tau^2 (1 - tau)^2 D / T at tau = 1/2 is 1.875 D / T.
  EXPECT_DOUBLE_EQ(p.duration(), 1.875 * 500.0 / 0.2);
  EXPECT_NEAR(std::fabs(p.ahead(0.5 * p.duration()).rate(0)), 0.2, 1e-12);
  EXPECT_NEAR(p.ahead(0.5 * p.duration()).value(0), 1750.0, 1e-9);
  double peak = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    peak = std::fmax(peak, std::fabs(p.ahead(p.duration() * k / 10000.0).rate(0)));
  }
  EXPECT_LE(peak, 0.2 * (1 + 1e-9));
  const auto end = p.ahead(p.duration());
  EXPECT_EQ(end.value(0), 1500.0);
  EXPECT_EQ(end.rate(0), 0.0);
  EXPECT_EQ(end.accel(0), 0.0);
  // Just before the end the quintic is at rest to O(tau^3): no jump when it hands over.
  const auto before = p.ahead(p.duration() - 1e-3);
  EXPECT_NEAR(before.value(0), 1500.0, 1e-9);
  EXPECT_NEAR(before.rate(0), 0.0, 1e-9);
  EXPECT_NEAR(before.accel(0), 0.0, 1e-6);
}

TEST(SmoothProfile, RateAndAccelerationAreTheDerivativesOfTheValue) {
  P3 p;
  p.reset(P3::Vector(1.0, -2.0, 3.0));
  p.command(P3::Vector(40.0, 10.0, -30.0), 1.0);
  const double h = 1e-2;
  for (double t : {3.0, 11.0, 25.0, 0.7 * p.duration()}) {
    const auto m = p.ahead(t - h), c = p.ahead(t), q = p.ahead(t + h);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(c.rate(i), (q.value(i) - m.value(i)) / (2 * h), 1e-6) << t;
      EXPECT_NEAR(c.accel(i), (q.rate(i) - m.rate(i)) / (2 * h), 1e-7) << t;
    }
  }
}

TEST(SmoothProfile, ANewGoalMidwayKeepsValueRateAndAccelerationContinuous) {
  P1 p;
  p.reset(P1::Vector(2000.0));
  p.command(P1::Vector(1500.0), 0.2);
  const double t_switch = 1000.0;
  p.advance(t_switch);
  const auto was = p.ahead(0.0);
  ASSERT_GT(std::fabs(was.rate(0)), 0.05);
  p.command(P1::Vector(1800.0), 0.2);
  const auto now = p.ahead(0.0);
  EXPECT_NEAR(now.value(0), was.value(0), 1e-9);
  EXPECT_NEAR(now.rate(0), was.rate(0), 1e-12);
  EXPECT_NEAR(now.accel(0), was.accel(0), 1e-12);
  double peak = 0.0;
  for (int k = 0; k <= 10000; ++k) {
    peak = std::fmax(peak, std::fabs(p.ahead(p.duration() * k / 10000.0).rate(0)));
  }
  EXPECT_LE(peak, 0.2 * 1.01);  // the duration is grown until the 64-point sampled peak fits
  EXPECT_EQ(p.ahead(p.duration()).value(0), 1800.0);
}

TEST(SmoothProfile, ZeroRateIsAStep) {
  P1 p;
  p.reset(P1::Vector(2000.0));
  p.command(P1::Vector(1500.0), 0.0);
  EXPECT_EQ(p.ahead(0.0).value(0), 1500.0);
  EXPECT_FALSE(p.active());
}

}  // namespace
