// Lyapunov attitude tracker (corrected Eqs. 37-40) and two-thruster allocation (Eqs. 32-35).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/allocation.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/tracker.hpp"

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Status;
using fsw::gnc::Vec2;

namespace {
// Reference: psi_d(t) = 0.3 sin(0.01 t) + 0.2 (smooth, known derivatives).
rc::ReferenceAngle ref_at(double t) {
  rc::ReferenceAngle r;
  r.psi = 0.3 * std::sin(0.01 * t) + 0.2;
  r.psi_dot = 0.003 * std::cos(0.01 * t);
  r.psi_ddot = -3e-5 * std::sin(0.01 * t);
  r.accel = 1.0;
  return r;
}

// Integrates psi_ddot = T/Jz (Eqs. 30-31) with a torque law, returns final |e| and whether the
// Lyapunov function of Eq. (37) ever increased.
struct Run { double final_err; bool lyapunov_increased; };
template <typename Law>
Run run(Law law, double e0, double edot0) {
  const double jz = 60.0;
  double psi = ref_at(0.0).psi + e0;
  double psi_dot = ref_at(0.0).psi_dot + edot0;
  const double h = 1e-3;
  double l_prev = 1e300;
  bool inc = false;
  for (int i = 0; i < 30000; ++i) {
    const double t = i * h;
    const auto r = ref_at(t);
    const double torque = law(rc::AttitudeState{psi, psi_dot}, r);
    // semi-implicit Euler is enough for the monotonicity check at h = 1 ms
    psi_dot += h * torque / jz;
    psi += h * psi_dot;
    const auto r1 = ref_at(t + h);
    const double e = psi - r1.psi;
    const double ed = psi_dot - r1.psi_dot;
    const double l = 0.5 * e * e + 0.5 * ed * ed;  // Eq. (37)
    if (l > l_prev + 1e-9) {
      inc = true;
    }
    l_prev = l;
  }
  return {std::fabs(psi - ref_at(30.0).psi), inc};
}
}  // namespace

TEST(Tracker, CorrectedEq39ConvergesAndLyapunovDecreases) {
  const rc::TrackerGains g{1.0, 2.0};
  const auto res = run(
      [&](const rc::AttitudeState& s, const rc::ReferenceAngle& r) {
        double tq = 0.0;
        EXPECT_EQ(rc::lyapunov_torque(g, 60.0, s, r, tq), Status::kOk);
        return tq;
      },
      0.3, -0.1);
  // e(t) ~ (1 + t) e^-t: after 30 s |e| < 1e-10 in theory; Euler at 1 ms leaves ~1e-6.
  EXPECT_LT(res.final_err, 1e-5);
  EXPECT_FALSE(res.lyapunov_increased);  // Eq. (40): L_dot = -K e_dot^2 <= 0
}

TEST(Tracker, PrintedEq39HasNoAngleFeedback) {
  // Printed Eq. (39): T/J = psi_d_ddot - psi_dot + psi_d_dot - K (psi_dot - psi_d_dot). A
  // constant initial angle error is never removed.
  const double k = 2.0;
  const auto res = run(
      [&](const rc::AttitudeState& s, const rc::ReferenceAngle& r) {
        return 60.0 * (r.psi_ddot - (1.0 + k) * (s.psi_dot - r.psi_dot));
      },
      0.3, 0.0);
  EXPECT_GT(res.final_err, 0.29);
}

TEST(Allocation, Eq35SolvesForceAndTorque) {
  const rc::VehicleParams v;  // 200 kg, 60 kg m^2, arms 0.5 / -0.5 m (Sec. 4)
  rc::Allocation a;
  ASSERT_EQ(rc::allocate_thrusters(v, 5e-5, 1e-3, a), Status::kOk);
  EXPECT_NEAR(a.f1 + a.f2, v.mass * 5e-5, 1e-18);
  EXPECT_NEAR(rc::thrust_torque(v, a.f1, a.f2), 1e-3, 1e-18);
  EXPECT_FALSE(a.negative_requested);
  // Torque beyond beta1 * m|u| = 5e-3 N m needs a negative f2: detected and clipped.
  ASSERT_EQ(rc::allocate_thrusters(v, 5e-5, 6e-3, a), Status::kOk);
  EXPECT_TRUE(a.negative_requested);
  EXPECT_LT(a.f2_raw, 0.0);
  EXPECT_EQ(a.f2, 0.0);
  double lo = 0.0;
  double hi = 0.0;
  ASSERT_EQ(rc::torque_limits(v, 5e-5, lo, hi), Status::kOk);
  EXPECT_NEAR(lo, -5e-3, 1e-18);
  EXPECT_NEAR(hi, 5e-3, 1e-18);
  rc::VehicleParams bad = v;
  bad.beta2 = bad.beta1;
  EXPECT_EQ(rc::allocate_thrusters(bad, 5e-5, 0.0, a), Status::kSingularMatrix);
  EXPECT_EQ(rc::allocate_thrusters(v, std::nan(""), 0.0, a), Status::kInvalidInput);
}

TEST(Allocation, ThrustPointsAlongPsi) {
  // Corrected Eq. (33): thrust along +psi, so tracking psi_d = atan2(u_yd, u_xd) reproduces
  // u_d. The printed R(psi) would give the mirror image (angle -psi).
  const rc::VehicleParams v;
  const double psi = 0.7;
  const Vec2 u = rc::thrust_acceleration(v, 0.004, 0.006, psi);
  EXPECT_NEAR(std::atan2(u(1), u(0)), psi, 1e-15);
  EXPECT_NEAR(u.norm(), 0.01 / v.mass, 1e-18);
}

TEST(ControllerStep, StartupClampKeepsThrustPositive) {
  // Satellite inertially fixed at t0 (psi_dot = -Omega) while the reference turns: the
  // unconstrained tracker asks for a negative thrust, the clamped one does not.
  rc::MinEnergyPlan p;
  p.omega = 6.313e-4;
  p.t0 = 0.0;
  p.tf = 10000.0;
  p.Lambda = 4e-5;
  p.T0 = -5e-6;
  p.Theta = 0.45;
  rc::InputSample in;
  ASSERT_EQ(rc::evaluate_input(p, 0.0, in), Status::kOk);
  rc::ReferenceAngle r;
  ASSERT_EQ(rc::reference_angle(in, r), Status::kOk);
  const rc::AttitudeState s{r.psi, -p.omega};
  rc::StepConfig cfg;
  cfg.limit_torque = false;
  rc::StepOutput out;
  ASSERT_EQ(rc::controller_step(p, rc::VehicleParams{}, cfg, 0.0, s, out), Status::kOk);
  EXPECT_TRUE(out.allocation.negative_requested);
  cfg.limit_torque = true;
  ASSERT_EQ(rc::controller_step(p, rc::VehicleParams{}, cfg, 0.0, s, out), Status::kOk);
  EXPECT_FALSE(out.allocation.negative_requested);
  EXPECT_TRUE(out.torque_limited);
  EXPECT_GE(out.allocation.f1_raw, 0.0);
  EXPECT_GE(out.allocation.f2_raw, 0.0);
}
