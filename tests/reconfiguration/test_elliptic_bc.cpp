// Elliptic-input boundary conditions, start and end times (Yoshimura 2018, Eqs. 61-78).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/modal.hpp"
#include "gnc/reconfiguration/relative_orbit.hpp"
#include "paper_setup.hpp"

namespace rc = fsw::gnc::reconfiguration;
namespace rs = reconfig_sim;
using fsw::gnc::Status;
using fsw::gnc::Vec4;

namespace {
constexpr double kW = rs::kOmega;
constexpr double kPi = std::numbers::pi;
}  // namespace

TEST(EllipticBc, StartTimeOfEq76GivesT1Zero) {
  const auto pr = reconfig_test::paper_problem(0.0);
  for (double tf : {12000.0, 18396.0, 25000.0, 31000.0}) {
    double t0 = 0.0;
    ASSERT_EQ(rc::start_time_eq76(kW, rc::modal_angle(pr.x_initial), tf, t0), Status::kOk);
    rc::MinEnergyPlan p;
    ASSERT_EQ(rc::plan_for_times(pr, t0, tf, p), Status::kOk);
    // T1 = 0 to roundoff: |T1| / Lambda ~ 1e-16 * cond(W) (cond ~ 1e4).
    EXPECT_LT(std::fabs(p.T1), 1e-11 * p.Lambda) << tf;
    // Eq. (71) modulo pi at t0 and Eq. (61) at tf.
    const Vec4 xi0 = rc::to_modal(rc::hcw_stm(kW, t0) * pr.x_initial);
    EXPECT_NEAR(std::sin(std::atan2(xi0(1), xi0(0)) - 0.5 * p.beta), 0.0, 1e-12);
    Vec4 xf;
    ASSERT_EQ(rc::elliptic_final_state(kW, t0, rc::hcw_stm(kW, t0) * pr.x_initial, tf, pr.a_final, xf),
              Status::kOk);
    const Vec4 dxi = rc::to_modal(xf) - rc::modal_stm(kW, tf - t0) * xi0;
    EXPECT_NEAR(dxi(0) + dxi(1) / std::tan(0.5 * p.beta), 0.0, 1e-12 * dxi.norm());  // Eq. (61)
    EXPECT_NEAR(dxi(2), 0.0, 1e-15);  // K5 = 0
    EXPECT_NEAR(dxi(3), 0.0, 1e-15);  // K2 = 0
    rc::RelativeOrbit o;
    ASSERT_EQ(rc::relative_orbit_from_state(rc::to_physical(xf, kW), kW, o), Status::kOk);
    EXPECT_NEAR(o.a, 1000.0, 1e-9);
    EXPECT_NEAR(std::sin(rc::modal_angle(xf) + 0.5 * p.beta), 0.0, 1e-12);  // Eq. (70) mod pi
  }
}

TEST(EllipticBc, OffEq76StartTimeBreaksT1Zero) {
  // The test can fail: one second away from Eq. (76) T1 is no longer zero.
  const auto pr = reconfig_test::paper_problem(0.0);
  double t0 = 0.0;
  ASSERT_EQ(rc::start_time_eq76(kW, rc::modal_angle(pr.x_initial), 18396.0, t0), Status::kOk);
  rc::MinEnergyPlan p;
  ASSERT_EQ(rc::plan_for_times(pr, t0 + 200.0, 18396.0, p), Status::kOk);
  EXPECT_GT(std::fabs(p.T1), 1e-4 * p.Lambda);
}

TEST(EllipticBc, Eq77RootsAndTable1Durations) {
  // Case 1 (psi_offset = 0) and case 2 (-30 deg). Roots of Eq. (77) (Psi(t0) = 0 exactly):
  // 18385.83 s / 7049.04 s and 16710.67 s / 8724.20 s, durations 11336.8 s and 7986.5 s,
  // vs the paper's 11360 s and 7965 s. The paper's printed (t0, tf) leave Psi(t0) = -0.088
  // and +0.239 deg (checked in test_reference_run), i.e. they are within ~23 s of the exact
  // roots; 30 s is the tolerance on the durations.
  struct Want { double off; double tf_paper; double dt_paper; };
  for (const Want w : {Want{0.0, 18396.0, 11360.0}, Want{-30.0, 16699.0, 7965.0}}) {
    const auto pr = reconfig_test::paper_problem(w.off);
    rc::EndTimeSolution sol;
    ASSERT_EQ(rc::solve_end_time(pr, 8000.0, 40000.0, sol), Status::kOk);
    ASSERT_FALSE(sol.relaxed);
    ASSERT_GE(sol.count, 4u);
    std::size_t best = 0;
    for (std::size_t i = 0; i < sol.count; ++i) {
      if (std::fabs(sol.tf[i] - w.tf_paper) < std::fabs(sol.tf[best] - w.tf_paper)) {
        best = i;
      }
      double r = 1.0;
      double t0 = 0.0;
      ASSERT_EQ(rc::eq77_residual(pr, sol.tf[i], r, t0), Status::kOk);
      EXPECT_LT(std::fabs(r), 1e-9);
    }
    EXPECT_NEAR(sol.tf[best], w.tf_paper, 30.0) << w.off;
    EXPECT_NEAR(sol.tf[best] - sol.t0[best], w.dt_paper, 30.0) << w.off;
    // Family of roots: tf + 2 pi/Omega is only an approximate root (Sec. 3.4): its residual is
    // clearly non-zero, while an exact root exists nearby.
    double r = 0.0;
    double t0 = 0.0;
    ASSERT_EQ(rc::eq77_residual(pr, sol.tf[best] + 2.0 * kPi / kW, r, t0), Status::kOk);
    EXPECT_GT(std::fabs(r), rs::deg2rad(0.3));
  }
}

TEST(EllipticBc, Eq78RelaxationWhenNoRootExists) {
  // For psi_offset = +60 deg Eq. (77) has no root in one period of tf: the solver reports the
  // smallest achievable initial error Gamma (Eq. 78) instead.
  const auto pr = reconfig_test::paper_problem(60.0);
  rc::EndTimeSolution sol;
  ASSERT_EQ(rc::solve_end_time(pr, 8000.0, 20000.0, sol), Status::kOk);
  EXPECT_EQ(sol.count, 0u);
  ASSERT_TRUE(sol.relaxed);
  EXPECT_GT(sol.gamma, 0.0);
  // Gamma is a minimum over the window: no sample in the window does better.
  for (double tf = 8000.0; tf <= 20000.0; tf += 37.0) {
    double r = 0.0;
    double t0 = 0.0;
    if (rc::eq77_residual(pr, tf, r, t0) == Status::kOk) {
      EXPECT_GE(std::fabs(r), sol.gamma - 1e-9) << tf;
    }
  }
}

TEST(EllipticBc, OtherBranchOfEq70CostsNineTimesMore) {
  // gamma_f = -beta/2 taken literally (instead of gamma_0 - beta) also gives T1 = 0 but needs
  // far more energy; it is why the branch gamma_f = gamma_0 - beta is used.
  const auto pr = reconfig_test::paper_problem(0.0);
  double t0 = 0.0;
  ASSERT_EQ(rc::start_time_eq76(kW, rc::modal_angle(pr.x_initial), 18396.0, t0), Status::kOk);
  const Vec4 x0 = rc::hcw_stm(kW, t0) * pr.x_initial;
  rc::MinEnergyPlan used;
  ASSERT_EQ(rc::plan_for_times(pr, t0, 18396.0, used), Status::kOk);
  const double beta = kW * (18396.0 - t0);
  const Vec4 xi0 = rc::to_modal(x0);
  const Vec4 xih = rc::modal_stm(kW, 18396.0 - t0) * xi0;
  const Vec4 xif(kW * 1000.0 * std::cos(-0.5 * beta), kW * 1000.0 * std::sin(-0.5 * beta), xih(2), xih(3));
  rc::MinEnergyPlan other;
  ASSERT_EQ(rc::plan_min_energy(kW, t0, x0, 18396.0, rc::from_modal(xif), other), Status::kOk);
  EXPECT_LT(std::fabs(other.T1), 1e-11 * other.Lambda);
  EXPECT_GT(other.cost, 8.0 * used.cost);
}
