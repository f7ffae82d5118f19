// The PD add-on of Eq. (89) in KEEP, closed loop against the plant with the Eq. (90)
// disturbance (f_D = 2.418e-6 N, noise off), thruster commands through the CAN codec and the
// loopback bus as in the SIL. The reference X_ref is the undisturbed controlled trajectory from
// the state at KEEP entry; with the PD on, the follower holds it to the static deflection
// f_D / K_P = 4.8e-6 m, and the constraint errors e1, e2 (which the closed-form law alone lets
// the disturbance push to ~(f_D/m)/beta_i) shrink accordingly.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "executive/sensor_boundary.hpp"
#include "gnc/formation_keeping/pd_reference.hpp"
#include "io/loopback_can.hpp"
#include "sil_fixture.hpp"

namespace {

struct PdRun {
  double e1_max = 0.0;       // max |e1| over the last 5 % of the run, m
  double e2_max = 0.0;       // max |e2| over the last 5 %, m
  double ref_err_max = 0.0;  // max |X_ref - X| over the last 5 %, m
  double ref_err_peak = 0.0; // max |X_ref - X| over the whole run, m
  std::uint32_t failures = 0;
  std::uint32_t resets = 0;
  std::uint32_t saturations = 0;
  bool pd_active_last = false;
};

PdRun run(bool pd, std::int64_t steps) {
  constexpr double kDt = 0.1;
  const fsw::sim::Cho2013Scenario sc = fsw::test::paper_scenario();
  fsw::sim::PlantConfig pc;
  pc.earth = sc.earth;
  pc.mass = sc.mass;
  pc.inertia = sc.inertia;
  pc.disturbance = true;
  pc.disturbance_fd = sc.disturbance_fd;
  pc.disturbance_rate = sc.mean_motion();
  fsw::sim::Plant plant(pc, fsw::test::initial_plant_state(sc));
  fsw::executive::GncConfig cfg = fsw::test::gnc_config(sc);
  cfg.pd.enabled = pd;
  fsw::executive::GncCycle gnc;
  EXPECT_TRUE(gnc.init(cfg));
  fsw::executive::CycleOutput out;
  fsw::io::LoopbackCanBus bus;
  fsw::io::ThrusterCommandAssembler assembler;
  PdRun r;
  const std::int64_t last5 = steps - steps / 20;
  for (std::int64_t k = 0; k < steps; ++k) {
    const fsw::sim::PlantState& x = plant.state();
    if (k >= last5) {
      const fsw::sim::TruthErrors te = fsw::sim::truth_errors(x, sc.rho0, sc.earth);
      r.e1_max = std::max(r.e1_max, std::fabs(te.e1));
      r.e2_max = std::max(r.e2_max, std::fabs(te.e2));
    }
    (void)gnc.offer_sensor(fsw::test::sensor_from(x, k, kDt), k * gnc.config().base_period_ns);
    gnc.step(static_cast<std::uint64_t>(k), &out);
    if (out.pd.active) {
      const double e = out.pd.error.norm();
      r.ref_err_peak = std::max(r.ref_err_peak, e);
      if (k >= last5) r.ref_err_max = std::max(r.ref_err_max, e);
    }
    for (const auto& f : out.frames) (void)bus.endpoint(0).send(f);
    fsw::io::CanFrame f{};
    bool got = false;
    while (bus.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
      got = assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete || got;
    }
    EXPECT_TRUE(got);
    (void)plant.advance(kDt, assembler.command().thrust_n);
  }
  r.failures = gnc.counters().gnc_failures;
  r.resets = gnc.counters().pd_resets;
  r.saturations = gnc.counters().saturations;
  r.pd_active_last = out.pd.active;
  return r;
}

TEST(PdAddon, HoldsTheUndisturbedReferenceAndShrinksTheConstraintErrors) {
  const double period = 2.0 * std::numbers::pi / fsw::test::paper_scenario().mean_motion();  // P_L, s
  const auto steps = static_cast<std::int64_t>(std::llround(PD_TEST_PERIODS * period / 0.1));
  const PdRun off = run(false, steps);
  const PdRun on = run(true, steps);
  std::printf("PD add-on, Eq. (90) disturbance, %.2f P_L: last 5%% |e1| %.3e -> %.3e m (x%.1f), "
              "|e2| %.3e -> %.3e m (x%.1f); |X_ref - X| last 5%% %.3e m, peak %.3e m\n",
              PD_TEST_PERIODS, off.e1_max, on.e1_max, off.e1_max / on.e1_max, off.e2_max, on.e2_max,
              off.e2_max / on.e2_max, on.ref_err_max, on.ref_err_peak);
  // After 2 P_L the start-up transient of the Eq. (86) initial errors (shared by the reference,
  // which starts from the same state) has decayed below the disturbance's effect; at 0.5 P_L it
  // still dominates e1, e2 (~3e-3 m in both runs). Measured: x37 for e1 and e2, i.e. the ratio of
  // the PD stiffness K_P/m = 0.077 s^-2 to the Baumgarte beta = 0.002 s^-2.
  EXPECT_GT(off.e1_max / on.e1_max, 10.0);
  EXPECT_GT(off.e2_max / on.e2_max, 10.0);
  EXPECT_LT(on.e1_max, 3e-5);
  EXPECT_LT(on.e2_max, 5e-5);
  // Static deflection |f_D| / K_P: |f_D| = sqrt(3) f_D (1 +- 0.1 on two axes) -> 8.4e-6 m
  // (4.8e-6 m per axis); measured 8.5e-6 m. The step response of the lightly damped PD
  // (zeta = K_D / (2 sqrt(K_P m)) = 0.006) overshoots to twice that: measured peak 1.7e-5 m.
  EXPECT_GT(on.ref_err_max, 4e-6);
  EXPECT_LT(on.ref_err_max, 1.2e-5);
  EXPECT_LT(on.ref_err_peak, 2.5e-5);
  EXPECT_EQ(off.failures, 0u);
  EXPECT_EQ(on.failures, 0u);
  EXPECT_EQ(off.resets, 0u);
  EXPECT_EQ(on.resets, 1u);  // once, at KEEP entry
  EXPECT_TRUE(on.pd_active_last);
  EXPECT_FALSE(off.pd_active_last);
}

}  // namespace

// The Eq. (89) reference propagation alone (gnc/formation_keeping/pd_reference.hpp): started at
// the measured state the error is zero; offset by (e, e') the force is K_D e' + K_P e; one RK4
// step moves the reference along its rate.
TEST(PdReference, StartsAtTheMeasurementAndGivesTheEq89Force) {
  namespace fk = fsw::gnc::fk;
  const fsw::sim::Cho2013Scenario sc = fsw::test::paper_scenario();
  const fsw::executive::GncConfig cfg = fsw::test::gnc_config(sc);
  const fsw::gnc::Measurement m =
      fsw::executive::to_measurement(fsw::test::sensor_from(fsw::test::initial_plant_state(sc), 0, 0.1));
  static fk::ControlOutput scratch;
  fk::PdReference ref = fk::pd_reference_at(m);
  fk::PdResult r;
  ASSERT_EQ(fk::pd_reference_step(cfg.fk, cfg.pd.gains, {}, m, 0.0, {}, &ref, &r, &scratch), fsw::gnc::Status::kOk);
  EXPECT_EQ(r.error.norm(), 0.0);
  EXPECT_EQ(r.force.norm(), 0.0);
  const fsw::gnc::Vec3 d0 = m.X - m.leader_r, dd0 = m.Xd - m.leader_v;
  EXPECT_LT((ref.d - (d0 + 0.1 * dd0)).norm(), 1e-3);  // moved by ~dt d' (plus dt^2/2 d'')

  ref = fk::pd_reference_at(m);
  const fsw::gnc::Vec3 e(1.0, -2.0, 0.5), ed(0.01, 0.0, -0.02);
  ref.d += e;
  ref.dd += ed;
  ASSERT_EQ(fk::pd_reference_step(cfg.fk, cfg.pd.gains, {}, m, 0.0, {}, &ref, &r, &scratch), fsw::gnc::Status::kOk);
  EXPECT_LT((r.error - e).norm(), 1e-9);
  EXPECT_LT((r.error_rate - ed).norm(), 1e-12);
  EXPECT_LT((r.force - (sc.kd * ed + sc.kp * e)).norm(), 1e-9);
  EXPECT_GT(r.force.norm(), 0.0);
}
