// HCW model (Eqs. 3, 6), relative-orbit parameters (Eqs. 7-14) and modal variables
// (Eqs. 21-29) of Yoshimura 2018, each checked against an independent computation.
#include <gtest/gtest.h>

#include <cmath>

#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/modal.hpp"
#include "gnc/reconfiguration/relative_orbit.hpp"

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Mat4;
using fsw::gnc::Vec2;
using fsw::gnc::Vec4;

namespace {
constexpr double kW = 6.313e-4;

// Independent propagation: RK4 on the physical HCW equations with a fine step.
Vec4 rk4_free(Vec4 p, double t, int n) {
  const double h = t / n;
  const Vec2 u = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec4 k1 = rc::hcw_derivative(p, u, kW);
    const Vec4 k2 = rc::hcw_derivative(p + 0.5 * h * k1, u, kW);
    const Vec4 k3 = rc::hcw_derivative(p + 0.5 * h * k2, u, kW);
    const Vec4 k4 = rc::hcw_derivative(p + h * k3, u, kW);
    p += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return p;
}
}  // namespace

TEST(HcwModel, StmMatchesNumericalIntegrationOfEq3) {
  const Vec4 p0(347.3, -3939.2, 0.4, -0.2);
  for (double t : {100.0, 3000.0, 12000.0}) {
    const Vec4 num = rk4_free(p0, t, 20000);
    const Vec4 stm = rc::to_physical(rc::hcw_stm(kW, t) * rc::to_scaled(p0, kW), kW);
    // RK4 with h <= 0.6 s: truncation error ~ (Omega h)^4 Omega t * |x| < 1e-9 m.
    EXPECT_LT((num - stm).head<2>().norm(), 1e-6) << t;
    EXPECT_LT((num - stm).tail<2>().norm(), 1e-9) << t;
  }
}

TEST(HcwModel, StmSatisfiesGroupPropertyAndDerivative) {
  const Mat4 a = rc::hcw_system_matrix(kW);
  const Mat4 p12 = rc::hcw_stm(kW, 5000.0);
  const Mat4 p1p2 = rc::hcw_stm(kW, 2000.0) * rc::hcw_stm(kW, 3000.0);
  EXPECT_LT((p12 - p1p2).cwiseAbs().maxCoeff(), 1e-12);
  const double h = 1e-2;
  const Mat4 dphi = (rc::hcw_stm(kW, 700.0 + h) - rc::hcw_stm(kW, 700.0 - h)) / (2.0 * h);
  EXPECT_LT((dphi - a * rc::hcw_stm(kW, 700.0)).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(RelativeOrbit, Eqs7To14ReproduceTheStm) {
  const Vec4 p0(120.0, -800.0, 0.35, -0.1);
  rc::RelativeOrbit o;
  ASSERT_EQ(rc::relative_orbit_from_state(p0, kW, o), fsw::gnc::Status::kOk);
  for (double t : {0.0, 1234.0, 9000.0}) {
    const Vec4 stm = rc::to_physical(rc::hcw_stm(kW, t) * rc::to_scaled(p0, kW), kW);
    EXPECT_LT((rc::relative_orbit_state(o, kW, t) - stm).cwiseAbs().maxCoeff(), 1e-9) << t;
  }
}

TEST(RelativeOrbit, PaperInitialStateIsLeaderCentred2000m) {
  const Vec4 p0(347.3, -3939.2, 0.5 * kW * -3939.2, -2.0 * kW * 347.3);
  rc::RelativeOrbit o;
  ASSERT_EQ(rc::relative_orbit_from_state(p0, kW, o), fsw::gnc::Status::kOk);
  EXPECT_NEAR(o.a, 2000.0, 0.02);  // rounded printed position: a = 1999.985 m
  EXPECT_NEAR(o.b, 0.0, 1e-15);
  EXPECT_NEAR(o.d, 0.0, 1e-12);
}

TEST(Modal, TransformIsInverseOfEigenvectorMatrix) {
  EXPECT_LT((rc::modal_transform() * rc::modal_transform_inverse() - Mat4::Identity())
                .cwiseAbs().maxCoeff(), 1e-15);
  // Eigenvector relations of Eqs. (16)-(20): A e1 = 0, A e2 = e1, A e3' = -Omega e4'... checked
  // through the modal system matrix of Eq. (28).
  const Mat4 am = rc::modal_transform() * rc::hcw_system_matrix(kW) * rc::modal_transform_inverse();
  EXPECT_LT((am - rc::modal_system_matrix(kW)).cwiseAbs().maxCoeff(), 1e-18);
  const rc::Mat42 bm = rc::modal_transform() * rc::hcw_input_matrix();
  EXPECT_LT((bm - rc::modal_input_matrix()).cwiseAbs().maxCoeff(), 1e-18);
}

TEST(Modal, Eq29IsTheModalStm) {
  for (double t : {0.0, 2500.0, 17000.0}) {
    const Mat4 m = rc::modal_transform() * rc::hcw_stm(kW, t) * rc::modal_transform_inverse();
    EXPECT_LT((m - rc::modal_stm(kW, t)).cwiseAbs().maxCoeff(), 1e-12) << t;
  }
}

TEST(Modal, Eq23NeedsYdotNotY) {
  // Corrected Eq. (23): xi1 = -3 Omega x - 2 ydot. Along a free trajectory xi1_dot = Omega xi2
  // (Eq. 28). The printed xi1 = -3 Omega x - 2 y violates it by orders of magnitude.
  const Vec4 p0(300.0, -1000.0, 0.2, -0.3);
  const double h = 0.5;
  auto state = [&](double t) { return rc::to_physical(rc::hcw_stm(kW, t) * rc::to_scaled(p0, kW), kW); };
  const Vec4 pm = state(1000.0 - h);
  const Vec4 pp = state(1000.0 + h);
  const Vec4 pc = state(1000.0);
  auto xi1_corr = [](const Vec4& p) { return -3.0 * kW * p(0) - 2.0 * p(3); };
  auto xi1_print = [](const Vec4& p) { return -3.0 * kW * p(0) - 2.0 * p(1); };
  const double rate_corr = (xi1_corr(pp) - xi1_corr(pm)) / (2.0 * h);
  const double rate_print = (xi1_print(pp) - xi1_print(pm)) / (2.0 * h);
  // Central difference, h = 0.5 s: truncation h^2/6 Omega^3 |xi1| ~ 5e-12 m/s^2.
  EXPECT_NEAR(rate_corr, kW * pc(2), 2e-11);
  EXPECT_GT(std::fabs(rate_print - kW * pc(2)), 1e-2);
  // Orbit parameters from the modal variables (text below Eq. 26).
  const Vec4 xi = rc::to_modal(rc::to_scaled(p0, kW));
  rc::RelativeOrbit o;
  ASSERT_EQ(rc::relative_orbit_from_state(p0, kW, o), fsw::gnc::Status::kOk);
  EXPECT_NEAR(std::hypot(xi(0), xi(1)) / kW, o.a, 1e-9);
  EXPECT_NEAR(-xi(2) / kW, o.d, 1e-9);  // "-Omega xi3" in the text is dimensionally -xi3/Omega
  EXPECT_NEAR(xi(3), o.b, 1e-15);
}
