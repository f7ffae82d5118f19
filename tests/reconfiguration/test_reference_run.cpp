// Section 4 reference run: translation + single-axis attitude with the tracker in the loop
// (HCW plant), against Table 1 of Yoshimura 2018.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/min_energy.hpp"
#include "paper_setup.hpp"

namespace rc = fsw::gnc::reconfiguration;
namespace rs = reconfig_sim;
using fsw::gnc::Status;

TEST(ReferenceRun, Table1DurationsFinalOrbitAndThrustPositivity) {
  for (const auto& pc : rs::kCases) {
    auto c = reconfig_test::paper_sim(pc);
    const rs::SimResult r = rs::simulate(c);
    ASSERT_EQ(r.status, Status::kOk) << pc.id;
    // Table 1 durations (the text's "11900 s" for case 1 is a misprint: 18396 - 7036 = 11360).
    EXPECT_DOUBLE_EQ(c.tf - c.t0, pc.table_dt);
    EXPECT_EQ(r.steps, std::lround(pc.table_dt / c.dt));
    // Final orbit size under HCW with the tracker in the loop: measured |a - 1000| < 1e-5 m.
    EXPECT_NEAR(r.final_a, 1000.0, 0.01) << pc.id;
    // Full final state (position and velocity/Omega): the start-up transient (attitude not yet
    // on the reference for ~3-20 s) leaves a few cm of phase error; measured 0.029, 0.063, 0.034 m.
    EXPECT_LT(r.final_state_error, 0.1) << pc.id;
    // Thrust positivity over the whole manoeuvre with the start-up handling.
    EXPECT_EQ(r.negative_steps, 0) << pc.id;
    EXPECT_GT(r.min_thrust, 0.0) << pc.id;
    EXPECT_GT(r.limited_steps, 0) << pc.id;        // the clamp was needed ...
    EXPECT_LT(r.last_limited_t - c.t0, 60.0) << pc.id;  // ... only during the start-up
    // Simulated attitude bound equals the exact bound of the reference (tracking error ~0).
    EXPECT_NEAR(r.max_abs_Psi, r.bound.exact, rs::deg2rad(0.05)) << pc.id;
  }
}

TEST(ReferenceRun, WithoutStartupHandlingNegativeThrustIsDetected) {
  auto c = reconfig_test::paper_sim(rs::kCases[0]);
  c.step.limit_torque = false;
  const rs::SimResult r = rs::simulate(c);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_GT(r.negative_steps, 0);
  EXPECT_LT(r.min_thrust, 0.0);
}

TEST(ReferenceRun, IdealActuationReachesTheTargetExactly) {
  for (const auto& pc : rs::kCases) {
    auto c = reconfig_test::paper_sim(pc);
    c.ideal_actuation = true;
    const rs::SimResult r = rs::simulate(c);
    ASSERT_EQ(r.status, Status::kOk);
    // RK4 with 0.1 s steps on the exact input: error ~1e-9 m.
    EXPECT_LT(r.final_state_error, 1e-6) << pc.id;
    EXPECT_NEAR(r.final_a, 1000.0, 1e-6) << pc.id;
  }
}

TEST(ReferenceRun, CostEq41TwoWaysAndWhatTable1Prints) {
  // J of Eq. (41) over [t0, tf]: closed form (Gramian) vs quadrature of the input applied in
  // the closed-loop simulation (zero-order-hold thrust magnitude m|u_d(t_k)|, so the
  // rectangle rule error is ~ dt/2 * |d(u^2)/dt| / u^2 ~ 1e-5 relative) and vs Simpson
  // quadrature of the ideal input (1e-12).
  // Measured J = 1.3468e-5, 2.5038e-5, 7.2756e-6 m^2/s^3. Table 1 prints 2.50e-5, 6.77e-5,
  // 1.06e-5: these equal the integral of the same Eq. (56)-(57) input over
  // [t0, tf + 2 pi/Omega] (one orbital period past tf): 2.5050e-5, 6.7653e-5, 1.0602e-5,
  // i.e. the paper integrated the input one extra orbit after the manoeuvre ended.
  for (const auto& pc : rs::kCases) {
    auto c = reconfig_test::paper_sim(pc);
    const rs::SimResult loop = rs::simulate(c);
    c.ideal_actuation = true;
    const rs::SimResult ideal = rs::simulate(c);
    ASSERT_EQ(loop.status, Status::kOk);
    ASSERT_EQ(ideal.status, Status::kOk);
    EXPECT_NEAR(loop.J_applied / loop.J_plan, 1.0, 1e-4) << pc.id;
    EXPECT_NEAR(ideal.J_applied / ideal.J_plan, 1.0, 1e-10) << pc.id;
    EXPECT_NEAR(rc::input_energy(loop.plan, c.t0, c.tf) / loop.J_plan, 1.0, 1e-12) << pc.id;
    // Eq. (41) over [t0, tf] is NOT Table 1's number (differs by 46-63 %) ...
    EXPECT_GT(std::fabs(loop.J_plan - pc.table_J) / pc.table_J, 0.3) << pc.id;
    // ... but one extra orbit of the same input matches it to the printed 3 digits.
    const double j_ext = rc::input_energy(loop.plan, c.t0, c.tf + 2.0 * std::numbers::pi / c.omega);
    // Tolerance: half a unit of the last printed digit (Table 1 prints 3 significant digits).
    EXPECT_NEAR(j_ext, pc.table_J, 0.5 * std::pow(10.0, std::floor(std::log10(pc.table_J)) - 2)) << pc.id;
  }
}

TEST(ReferenceRun, PaperTimesLeaveSmallInitialAttitudeErrors) {
  // Psi(t0) of the reference for the printed (t0, tf): nonzero because the printed times are
  // rounded/approximate roots of Eq. (77). Measured -0.088, +0.239, -1.090 deg.
  const double want[] = {-0.088, 0.239, -1.090};
  for (const auto& pc : rs::kCases) {
    const rs::SimResult r = rs::simulate(reconfig_test::paper_sim(pc));
    ASSERT_EQ(r.status, Status::kOk);
    EXPECT_NEAR(rs::rad2deg(r.Psi0), want[pc.id - 1], 0.002) << pc.id;
  }
}
