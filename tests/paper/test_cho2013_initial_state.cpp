// Section V's initial state: Eq. (84)'s n_L and P_L, and Eq. (87) obtained from Eq. (86) via
// Eq. (16), compared digit by digit with the print.
#include <gtest/gtest.h>

#include <cmath>

#include "reference/cho2013_scenario.hpp"

namespace {

const fsw::sim::Cho2013Scenario& scenario() {
  static const fsw::sim::Cho2013Scenario s =
      fsw::sim::load_cho2013_scenario(fsw::sim::default_cho2013_scenario_path());
  return s;
}

// |value - printed| must be within half a unit of the printed value's last digit.
void expect_printed(double value, double printed, double last_digit_unit, const char* what) {
  EXPECT_LE(std::fabs(value - printed), 0.5 * last_digit_unit + 1e-12 * std::fabs(printed))
      << what << ": computed " << value << ", printed " << printed;
}

TEST(Cho2013InitialState, MeanMotionAndPeriodOfEq84) {
  const auto& s = scenario();
  expect_printed(s.period(), 6.0524127e3, 1e-4, "P_L [s]");
  expect_printed(s.period() / 3600.0, 1.6812257, 1e-7, "P_L [h]");
  // Eq. (84) prints n_L = 1.0381292e-3, but 2 pi / P_L with its own P_L = 6052.4127 s gives
  // 1.03812903e-3 (and Eq. 85's x'(0) = 1000 n_L = 1.0381290 agrees): the print's last digit
  // is a misprint. n_L = sqrt(GM/r_L^3) with GM = 3.986004418e14 matches the consistent value.
  expect_printed(s.mean_motion(), 1.0381290e-3, 1e-10, "n_L [rad/s]");
  EXPECT_GT(std::fabs(s.mean_motion() - 1.0381292e-3), 1e-10);  // the misprint, documented
  // Eq. (85): the correct PCO rates x'(0) = rho0 n_L / 2, z'(0) = rho0 n_L.
  expect_printed(0.5 * s.rho0 * s.mean_motion(), 1.0381290, 1e-7, "x'(0) of Eq. 85");
  expect_printed(s.rho0 * s.mean_motion(), 2.0762581, 1e-7, "z'(0) of Eq. 85");
}

TEST(Cho2013InitialState, Eq87FromEq86ViaEq16) {
  const fsw::sim::InitialConditions ic = fsw::sim::initial_conditions(scenario());
  // Eq. (86)
  expect_printed(ic.hill_x.x(), 0.0244949, 1e-7, "x(0)");
  expect_printed(ic.hill_x.y(), 2000.0244949, 1e-7, "y(0)");
  expect_printed(ic.hill_x.z(), 0.0, 1e-7, "z(0)");
  expect_printed(ic.hill_xd.x(), 1.0401290, 1e-7, "x'(0)");
  expect_printed(ic.hill_xd.y(), 0.002, 1e-7, "y'(0)");
  expect_printed(ic.hill_xd.z(), 2.0762581, 1e-7, "z'(0)");
  // Eq. (87)
  expect_printed(ic.X.x(), 6.2162748e6, 1e-1, "X(0)");
  expect_printed(ic.X.y(), 3.5893689e6, 1e-1, "Y(0)");
  expect_printed(ic.X.z(), 1.9696396e3, 1e-4, "Z(0)");
  expect_printed(ic.Xd.x(), -646.8736516, 1e-7, "X'(0)");
  expect_printed(ic.Xd.y(), 1118.3457218, 1e-7, "Y'(0)");
  expect_printed(ic.Xd.z(), 7338.9841623, 1e-7, "Z'(0)");
}

TEST(Cho2013InitialState, Eq88QuaternionIsUnitOnlyToItsPrintedDigits) {
  const auto& s = scenario();
  EXPECT_NEAR(s.u0.squaredNorm() - 1.0, 3.87e-8, 1e-10);
  EXPECT_LT(std::fabs(s.u0.dot(s.ud0)), 1e-10);  // u . u' = 0 to its digits too
}

}  // namespace
