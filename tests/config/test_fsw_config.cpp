// fsw/app/fsw_config: every number of the executive configuration comes from the scenario file,
// or from the documented fallbacks (the values fsw has always used) -- not from struct defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "app/fsw_config.hpp"

namespace {

const std::string kDir = FSW_SCENARIO_DIR;

TEST(FswConfig, FormationKeepingScenario) {
  const fsw::app::FswScenario s = fsw::app::load_fsw_scenario(kDir + "/cho2013_sil.toml");
  const auto& g = s.cfg.gnc;
  EXPECT_EQ(g.fk.mass, 6.5);
  EXPECT_EQ(g.fk.inertia, fsw::gnc::Vec3(1.88, 1.88, 1.1));
  EXPECT_EQ(g.fk.j0, 1.0);
  EXPECT_EQ(g.fk.rho0, 2000.0);
  for (const auto& gain : g.fk.gains) {
    EXPECT_EQ(gain.alpha, 0.002);
    EXPECT_EQ(gain.beta, 0.002);
  }
  EXPECT_EQ(g.max_thrust, 0.01);
  EXPECT_EQ(g.stale_limit, 100u);
  EXPECT_TRUE(g.midpoint_hold);
  EXPECT_EQ(g.rho0_rate, 0.2);
  EXPECT_EQ(g.target_rate, 1.0);
  EXPECT_FALSE(g.pd.enabled);
  EXPECT_EQ(g.pd.gains.kd, 0.02);
  EXPECT_EQ(g.pd.gains.kp, 0.5);
  EXPECT_FALSE(g.reconfig.enabled);
  EXPECT_EQ(s.cfg.base_period_ns, 100000000);
  EXPECT_FALSE(s.mode.has_value());
  EXPECT_EQ(s.keep_missing, "");  // KEEP can fly it
  EXPECT_EQ(s.pd_missing, "");
}

TEST(FswConfig, ReconfigurationScenario) {
  const fsw::app::FswScenario s = fsw::app::load_fsw_scenario(kDir + "/yoshimura2018_case2_sil.toml");
  const auto& rc = s.cfg.gnc.reconfig;
  ASSERT_TRUE(rc.enabled);
  EXPECT_EQ(rc.omega, 6.313e-4);
  EXPECT_EQ(rc.x_i, 347.3);
  EXPECT_EQ(rc.y_i, -3939.2);
  EXPECT_EQ(rc.a_final, 1000.0);
  EXPECT_EQ(rc.psi_offset, -30.0 * std::numbers::pi / 180.0);
  EXPECT_EQ(rc.t0, 8734.0);
  EXPECT_EQ(rc.tf, 16699.0);
  EXPECT_EQ(rc.vehicle.mass, 200.0);
  EXPECT_EQ(rc.vehicle.jz, 60.0);
  EXPECT_EQ(rc.vehicle.beta1, 0.5);
  EXPECT_EQ(rc.vehicle.beta2, -0.5);
  EXPECT_EQ(rc.step.gains.k_angle, 1.0);
  EXPECT_EQ(rc.step.gains.k_rate, 2.0);
  EXPECT_EQ(rc.step.torque_margin, 0.95);
  EXPECT_EQ(rc.max_thrust, 0.01677);
  EXPECT_EQ(s.cfg.gnc.max_thrust, 0.01677);  // [fsw].max_thrust serves both laws
  EXPECT_EQ(s.cfg.gnc.stale_limit, 100u);
  EXPECT_EQ(s.mode, std::optional<std::string>("reconfig"));
  // Formation-keeping numbers the file leaves out: neutral, and KEEP is refused without them.
  EXPECT_EQ(s.cfg.gnc.fk.mass, 0.0);
  EXPECT_EQ(s.cfg.gnc.fk.rho0, 0.0);
  EXPECT_EQ(s.cfg.gnc.fk.gains[0].alpha, 0.0);
  EXPECT_NE(s.keep_missing.find("[fsw].mass is missing"), std::string::npos) << s.keep_missing;
  EXPECT_NE(s.pd_missing.find("[fsw.pd].kd is missing"), std::string::npos) << s.pd_missing;
}

TEST(FswConfig, WithoutAFileOnlyDesignFallbacksAndNoKeep) {
  const fsw::app::FswScenario s = fsw::app::fsw_scenario_without_file();
  const auto& g = s.cfg.gnc;
  EXPECT_EQ(g.fk.mass, 0.0);  // no vehicle's numbers in the flight software
  EXPECT_EQ(g.fk.rho0, 0.0);
  for (const auto& gain : g.fk.gains) {
    EXPECT_EQ(gain.alpha, 0.0);
    EXPECT_EQ(gain.beta, 0.0);
  }
  EXPECT_FALSE(s.keep_missing.empty());
  EXPECT_EQ(g.max_thrust, 0.01);
  EXPECT_EQ(g.stale_limit, 5u);
  EXPECT_FALSE(g.pd.enabled);
  EXPECT_FALSE(g.reconfig.enabled);
  EXPECT_EQ(s.cfg.base_period_ns, 100000000);
}

// The [fleet] table comes with the one load of the file: follower K of nested PCOs flies
// radii_m[K-1]; a follower the fleet does not list (and a PCO fleet) keeps [fsw].rho0.
TEST(FswConfig, NestedPcoScenarioGivesEachFollowerItsOwnRadius) {
  std::stringstream base;
  base << std::ifstream(kDir + "/cho2013_sil.toml").rdbuf();
  const std::string path = (std::filesystem::temp_directory_path() / "fsw_config_nested_fleet.toml").string();
  std::ofstream(path) << base.str() << "\n[fleet]\nfollowers = 3\nplacement = \"nested\"\nradii_m = [1000, 3000.5, 2500]\n";
  const double expected[] = {1000.0, 3000.5, 2500.0, 2000.0};  // follower 4: not in the fleet, [fsw].rho0
  for (std::uint32_t id = 1; id <= 4; ++id) {
    fsw::app::FswScenario s = fsw::app::load_fsw_scenario(path);
    EXPECT_EQ(s.fleet.followers, 3);
    EXPECT_EQ(s.cfg.gnc.fk.rho0, 2000.0) << "before fly_as_follower: [fsw].rho0";
    fsw::app::fly_as_follower(id, &s);
    EXPECT_EQ(s.cfg.gnc.fk.rho0, expected[id - 1]) << "follower " << id;
  }
  fsw::app::FswScenario pco = fsw::app::load_fsw_scenario(kDir + "/cho2013_sil.toml");
  fsw::app::fly_as_follower(2, &pco);
  EXPECT_EQ(pco.cfg.gnc.fk.rho0, 2000.0);
}

}  // namespace
