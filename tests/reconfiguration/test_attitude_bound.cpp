// Inertial attitude angle (Eq. 36) and its maximum bound (Eq. 79 + Newton), Table 1.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "paper_setup.hpp"

namespace rc = fsw::gnc::reconfiguration;
namespace rs = reconfig_sim;
using fsw::gnc::Status;

TEST(AttitudeBound, Table1EstimatedAndExactBounds) {
  // Table 1 prints one decimal. Tolerances: 0.2 deg (cases 1-2), 0.3 deg (case 3, whose
  // tf = 18396 + 2 pi/Omega is only an approximate root of Eq. 77; Psi(t0) = -1.09 deg).
  // Measured: 34.39/35.18, 47.98/50.77, 32.26/32.50 deg.
  for (const auto& pc : rs::kCases) {
    const auto pr = reconfig_test::paper_problem(pc.psi_offset_deg);
    rc::MinEnergyPlan p;
    ASSERT_EQ(rc::plan_for_times(pr, pc.t0, pc.tf, p), Status::kOk);
    rc::AttitudeBound b;
    ASSERT_EQ(rc::attitude_bound(p, pr.psi_offset, b), Status::kOk);
    const double tol = pc.id == 3 ? 0.3 : 0.2;
    EXPECT_NEAR(rs::rad2deg(b.estimated), pc.table_bound_est, tol) << pc.id;
    EXPECT_NEAR(rs::rad2deg(b.exact), pc.table_bound_exact, tol) << pc.id;
    // Independent exact bound: dense scan of |Psi| (0.5 s grid; |Psi''| < 1e-6 rad/s^2 so the
    // grid misses the peak by < 1e-7 rad).
    double scan = 0.0;
    for (double t = pc.t0; t <= pc.tf; t += 0.5) {
      rc::InertialReference r;
      ASSERT_EQ(rc::reference_inertial_attitude(p, pr.psi_offset, t, r), Status::kOk);
      scan = std::max(scan, std::fabs(r.Psi));
    }
    EXPECT_NEAR(b.exact, scan, 1e-6) << pc.id;
    EXPECT_GE(b.exact, b.estimated);
  }
}

TEST(AttitudeBound, Eq79IsExactWhenT0IsZero) {
  // Synthetic plan with T0 = T1 = 0: the Eq. (79) instants are exact stationary points of Psi.
  rc::MinEnergyPlan p;
  p.omega = rs::kOmega;
  p.t0 = 1000.0;
  p.tf = 1000.0 + 3.0 * std::numbers::pi / rs::kOmega;
  p.beta = p.omega * (p.tf - p.t0);
  p.Lambda = 3e-5;
  p.Theta = 0.4;
  const double ac = std::acos(-1.0 / 3.0);
  // Psi = (Omega t0 + Theta + pi/2 + psi_offset) + g(p), g(p) = p - atan(tan(p)/2): choose the
  // offset that centres the oscillation on zero.
  const double off = -(p.omega * p.t0 + p.Theta + 0.5 * std::numbers::pi);
  for (double sgn : {1.0, -1.0}) {
    for (int k = 0; k < 3; ++k) {
      const double t = p.t0 + (2.0 * p.Theta + sgn * ac) / (2.0 * p.omega) + k * std::numbers::pi / p.omega;
      rc::InertialReference r;
      ASSERT_EQ(rc::reference_inertial_attitude(p, off, t, r), Status::kOk);
      EXPECT_NEAR(r.Psi_dot, 0.0, 1e-18);
    }
  }
  rc::AttitudeBound b;
  ASSERT_EQ(rc::attitude_bound(p, off, b), Status::kOk);
  EXPECT_NEAR(b.estimated, b.exact, 1e-12);
  // max g = atan(sqrt 2) - atan(sqrt 2 / 2) = asin(1/3) = 19.47 deg (at tan p = sqrt 2).
  EXPECT_NEAR(b.exact, std::asin(1.0 / 3.0), 1e-9);
}
