// Beyond the paper: shrinking-horizon re-planning against the nonlinear relative dynamics
// (Eqs. 1-2, R = (mu/Omega^2)^(1/3)) with and without navigation noise.
#include <gtest/gtest.h>

#include <cstdint>

#include "paper_setup.hpp"

namespace rs = reconfig_sim;
using fsw::gnc::Status;

namespace {
rs::SimResult run(const rs::PaperCase& pc, int replan, bool noise, std::uint64_t seed) {
  auto c = reconfig_test::paper_sim(pc);
  c.plant = rs::Plant::kNonlinear;
  c.replan_every = replan;
  if (noise) {
    c.sigma_pos = 0.03;    // m   (2-5 cm class relative navigation)
    c.sigma_vel = 0.0025;  // m/s (2-3 mm/s class)
    c.seed = seed;
  }
  return rs::simulate(c);
}
}  // namespace

TEST(Replanning, BeatsOpenLoopOnTheNonlinearPlant) {
  for (const auto& pc : rs::kCases) {
    const auto open = run(pc, 0, false, 0);
    ASSERT_EQ(open.status, Status::kOk);
    // Open loop on the nonlinear plant misses the HCW target by 0.65-4.5 m (measured); the
    // open-loop input does not use navigation, so noise does not change it.
    EXPECT_GT(open.final_state_error, 0.3) << pc.id;
    // Without noise: measured 0.034-0.036 m.
    const auto clean = run(pc, 600, false, 0);  // re-plan every 60 s
    ASSERT_EQ(clean.status, Status::kOk);
    EXPECT_GT(clean.replans, 100) << pc.id;
    EXPECT_LT(clean.final_state_error, 0.1) << pc.id;
    EXPECT_LT(clean.final_state_error, 0.2 * open.final_state_error) << pc.id;
    // With noise, three seeds: measured 0.02-0.25 m over seeds 1-5 (worst: case 3, 0.25 m vs
    // 0.65 m open loop). Each run must beat open loop by 2x, the mean by 4x.
    double sum = 0.0;
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const auto re = run(pc, 600, true, seed);
      ASSERT_EQ(re.status, Status::kOk);
      EXPECT_LT(re.final_state_error, 0.5 * open.final_state_error) << pc.id << " seed " << seed;
      sum += re.final_state_error;
      // Same energy to 0.1 % and the attitude within the open-loop bound + 0.5 deg.
      EXPECT_NEAR(re.J_applied / open.J_applied, 1.0, 1e-3) << pc.id;
      EXPECT_LT(re.max_abs_Psi, open.max_abs_Psi + rs::deg2rad(0.5)) << pc.id;
      EXPECT_EQ(re.negative_steps, 0) << pc.id;
    }
    EXPECT_LT(sum / 3.0, 0.25 * open.final_state_error) << pc.id;
  }
}

TEST(Replanning, RawNoisyMeasurementsAreNotEnough) {
  // Re-planning from raw 2.5 mm/s velocity measurements every 60 s chases the noise: far
  // worse than open loop (measured 88-210 m). The navigation filter is what makes it work.
  const auto& pc = rs::kCases[0];
  auto c = reconfig_test::paper_sim(pc);
  c.plant = rs::Plant::kNonlinear;
  c.replan_every = 600;
  c.sigma_pos = 0.03;
  c.sigma_vel = 0.0025;
  c.nav_filter = false;
  const auto raw = rs::simulate(c);
  const auto open = run(pc, 0, false, 0);
  ASSERT_EQ(raw.status, Status::kOk);
  EXPECT_GT(raw.final_state_error, 10.0 * open.final_state_error);
}
