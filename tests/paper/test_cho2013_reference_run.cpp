// The formation-keeping paper's Section V reproduced by the reference run (Eq. 70 integrated
// at 1e-13/1e-16): Fig. 8's final errors, the Baumgarte dynamics of Eq. (8), Fig. 10's first
// separation instant, Table 1's rank, Fig. 9 (no control) and Fig. 12 (PD add-on, Eq. 89-90).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "gnc/formation_keeping/control_law.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/orbit/hill_frame.hpp"
#include "reference/formation_reference.hpp"

namespace {

using fsw::sim::ReferenceMode;
using fsw::sim::ReferenceSummary;

const fsw::sim::Cho2013Scenario& scenario() {
  static const fsw::sim::Cho2013Scenario s =
      fsw::sim::load_cho2013_scenario(fsw::sim::default_cho2013_scenario_path());
  return s;
}

const ReferenceSummary& run(ReferenceMode mode) {
  static std::map<ReferenceMode, ReferenceSummary> cache;
  auto it = cache.find(mode);
  if (it == cache.end()) {
    fsw::sim::ReferenceOptions opt;
    opt.mode = mode;
    opt.log_dt = 5.0;
    it = cache.emplace(mode, fsw::sim::run_reference(scenario(), opt)).first;
  }
  return it->second;
}

TEST(Cho2013Reference, InitialPointingErrorIs102Degrees) {
  // Section V: theta(0) ~ 1.02 deg for the attitude of Eq. (88).
  EXPECT_NEAR(run(ReferenceMode::kControlled).initial.e3_deg, 1.02, 0.01);
}

TEST(Cho2013Reference, Fig8FinalErrors) {
  const ReferenceSummary& r = run(ReferenceMode::kControlled);
  EXPECT_EQ(r.worst_status, fsw::gnc::Status::kOk);
  // Paper: "of the order of 1e-7, 1e-7, 1e-6 and 1e-15" over [1.95, 2] P_L. Bounds: one
  // order above the paper's for e1..e3 (the Baumgarte decay e^{-alpha t/2} from the initial
  // errors gives 4e-7 m, 8e-7 m, 8e-6 deg); e4 starts at 3.9e-8 (Eq. 88's digits) and decays
  // to ~3e-13, above the paper's 1e-15 because our initial norm error is the print's.
  EXPECT_LE(r.window_max.e1, 1e-6);
  EXPECT_LE(r.window_max.e2, 2e-6);
  EXPECT_LE(r.window_max.e3_deg, 2e-5);
  EXPECT_LE(r.window_max.e4, 1e-12);
  // ... and they are genuinely "of the order" printed, not vanishing by accident.
  EXPECT_GT(r.window_max.e1, 1e-8);
  EXPECT_GT(r.window_max.e2, 1e-8);
  EXPECT_GT(r.window_max.e3_deg, 1e-7);
  RecordProperty("e1_max", std::to_string(r.window_max.e1));
  RecordProperty("e2_max", std::to_string(r.window_max.e2));
  RecordProperty("e3_max_deg", std::to_string(r.window_max.e3_deg));
  RecordProperty("e4_max", std::to_string(r.window_max.e4));
}

TEST(Cho2013Reference, EveryConstraintFollowsBaumgarteDynamicsEq8) {
  // phi_j(t) must follow phi'' + alpha phi' + beta phi = 0 from phi_j(0), phi_j'(0) over the
  // whole run: the deviation from the closed-form solution stays below 1e-6 of its maximum.
  const ReferenceSummary& r = run(ReferenceMode::kControlled);
  ASSERT_EQ(r.num_constraints, 5);
  for (int j = 0; j < r.num_constraints; ++j) {
    EXPECT_LE(r.phi_rel_deviation[static_cast<std::size_t>(j)], 1e-6) << "phi_" << j + 1;
  }
}

TEST(Cho2013Reference, SeparationPrincipleFirstHoldsAt0p0058367PL) {
  // Fig. 10: the three components of P1 A21^T alpha_{0,A} first vanish together at
  // t = 0.0058367 P_L. Matched here to the 5 printed significant digits.
  const ReferenceSummary& r = run(ReferenceMode::kControlled);
  ASSERT_FALSE(std::isnan(r.first_separation_time));
  EXPECT_NEAR(r.first_separation_time / r.period, 0.0058367, 0.5e-7);
}

TEST(Cho2013Reference, RankOfP1A21tIsOneThroughout) {
  // Section V: s = 2 and "the rank of P1 A21^T is always one throughout the maneuver".
  const ReferenceSummary& r = run(ReferenceMode::kControlled);
  EXPECT_EQ(r.rank_min, 1);
  EXPECT_EQ(r.rank_max, 1);
}

TEST(Cho2013Reference, WithoutControlErrorsGrowByOrdersOfMagnitude) {
  // Fig. 9: with no control force or torque the errors are larger "by several orders".
  const ReferenceSummary& c = run(ReferenceMode::kControlled);
  const ReferenceSummary& u = run(ReferenceMode::kUncontrolled);
  EXPECT_GT(u.window_max.e1, 1e4 * c.window_max.e1);
  EXPECT_GT(u.window_max.e2, 1e4 * c.window_max.e2);
  EXPECT_GT(u.window_max.e3_deg, 1e4 * c.window_max.e3_deg);
  EXPECT_GT(u.window_max.e1, 10.0);          // metres of drift
  EXPECT_GT(u.window_max.e1, 100.0 * std::fabs(u.initial.e1));  // grows from its initial error
}

TEST(Cho2013Reference, PdAddOnHoldsTheDisturbedFollowerWithinFdOverKp) {
  // Fig. 12: with Eq. (90)'s disturbance and the PD add-on of Eq. (89), the tracking error is
  // of order 1e-5 m, and quasi-static: K_P e balances f_D (the PD's natural frequency,
  // sqrt(K_P/m) = 0.28 rad/s, is far above n_L), so mean(X_ref - X) = -f_D/K_P on each axis
  // (the sin/cos parts of Eq. 90 average out over [P_L, 2 P_L]).
  const auto& s = scenario();
  const ReferenceSummary& r = run(ReferenceMode::kPd);
  EXPECT_EQ(r.worst_status, fsw::gnc::Status::kOk);
  const double expected = -s.disturbance_fd / s.kp;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(r.pd_error_mean(i), expected, 0.1 * std::fabs(expected)) << "axis " << i;
    EXPECT_LT(r.pd_error_max(i), 5e-5);
    EXPECT_GT(r.pd_error_max(i), 1e-6);
  }
}

TEST(Cho2013Reference, ThreeConstraintCaseHasP1ZeroAndEq75Force) {
  // Section IV case 1: with y = rho0 cos(n t), z = rho0 sin(n t), 2x = z the matrix A11 is
  // invertible, P1 = 0 and F^C = m (A11^-1 b1 - a1) (Eq. 75) at every instant.
  const auto& s = scenario();
  fsw::sim::ReferenceOptions opt;
  opt.mode = ReferenceMode::kThreeAxis;
  opt.log_dt = 50.0;
  const auto cfg = fsw::sim::controller_config(s, opt.mode);
  double worst = 0.0;
  int samples = 0;
  opt.on_sample = [&](const fsw::sim::ReferenceSample& smp) {
    namespace fk = fsw::gnc::fk;
    const auto lk = fsw::gnc::leader_kinematics_j2(smp.leader.r, smp.leader.v, s.earth);
    const auto hill = fsw::gnc::hill_frame(lk);
    const auto rel = fk::hill_relative(hill, lk, smp.follower.X, smp.follower.Xd);
    const fk::OrbitGains g{{s.alpha, s.alpha, s.alpha}, {s.beta, s.beta, s.beta}};
    const auto o = fk::three_axis_constraints(hill, rel, smp.t, {cfg.rho0}, cfg.omega0, cfg.phase0, g);
    const fsw::gnc::Vec3 f75 =
        s.mass * (o.A11.inverse() * o.b1 - fsw::gnc::gravity_j2(smp.follower.X, s.earth));
    worst = std::max(worst, (smp.control.force_eci - f75).norm() / f75.norm());
    EXPECT_EQ(smp.control.separation_rank, 0);
    EXPECT_LT(smp.control.separation.norm(), 1e-12 * smp.control.force_eci.norm() + 1e-18);
    ++samples;
  };
  const ReferenceSummary r = fsw::sim::run_reference(s, opt);
  EXPECT_EQ(r.worst_status, fsw::gnc::Status::kOk);
  EXPECT_GT(samples, 200);
  EXPECT_LT(worst, 1e-8);
  EXPECT_LE(r.window_max.e1, 1e-6);
  EXPECT_LE(r.window_max.e2, 2e-6);
  EXPECT_LE(r.window_max.e3_deg, 2e-5);
  // The Baumgarte check for the rows whose initial value is not zero (phi_z(0) = phi_z'(0) = 0
  // up to rounding, so only an absolute bound means anything for it).
  for (int j : {0, 2, 3, 4, 5}) {
    EXPECT_LE(r.phi_rel_deviation[static_cast<std::size_t>(j)], 1e-6) << "row " << j;
  }
}

}  // namespace
