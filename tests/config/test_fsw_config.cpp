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

// cho2013_sil.toml with a [fleet] table of these lines, written to a temporary file.
std::string fleet_scenario(const std::string& name, const std::string& fleet_lines) {
  std::stringstream base;
  base << std::ifstream(kDir + "/cho2013_sil.toml").rdbuf();
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << base.str() << "\n[fleet]\n" << fleet_lines;
  return path;
}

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
// radii_m[K-1]; a PCO fleet, or a file without [fleet] (sim --followers makes the fleet), keeps
// [fsw].rho0 for every follower.
TEST(FswConfig, NestedPcoScenarioGivesEachFollowerItsOwnRadius) {
  const std::string path = fleet_scenario("fsw_config_nested_fleet.toml",
                                          "followers = 3\nplacement = \"nested\"\nradii_m = [1000, 3000.5, 2500]\n");
  const double expected[] = {1000.0, 3000.5, 2500.0};
  for (std::uint32_t id = 1; id <= 3; ++id) {
    fsw::app::FswScenario s = fsw::app::load_fsw_scenario(path);
    EXPECT_EQ(s.fleet.followers, 3);
    EXPECT_EQ(s.cfg.gnc.fk.rho0, 2000.0) << "before fly_as_follower: [fsw].rho0";
    fsw::app::fly_as_follower(id, &s);
    EXPECT_EQ(s.cfg.gnc.fk.rho0, expected[id - 1]) << "follower " << id;
  }
  for (const std::uint32_t id : {2u, 7u, 32u}) {
    fsw::app::FswScenario pco = fsw::app::load_fsw_scenario(kDir + "/cho2013_sil.toml");
    EXPECT_FALSE(pco.fleet.in_file);
    fsw::app::fly_as_follower(id, &pco);
    EXPECT_EQ(pco.cfg.gnc.fk.rho0, 2000.0) << "follower " << id;
  }
}

// stale_limit base periods at most an hour, at the rate the fsw flies (the file's, or the 10 Hz
// fallback): rate 0.001 Hz with stale_limit 4294967295 was accepted and stale_limit x period
// overflowed int64 ns; now the period is at most 10 s and the product at most 3.6e12 ns.
TEST(FswConfig, StaleTimeAtMostAnHour) {
  std::stringstream base;
  base << std::ifstream(kDir + "/cho2013_sil.toml").rdbuf();
  const auto variant = [&](const std::string& name, const std::string& rate, const std::string& stale) {
    std::string text = base.str();
    text.replace(text.find("\nstale_limit = 100"), 18, "\nstale_limit = " + stale);
    const std::size_t fsw_rate = text.find("rate_hz = 10.0", text.find("\n[fsw]\n"));
    text.replace(fsw_rate, 14, rate.empty() ? std::string() : "rate_hz = " + rate);
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path) << text;
    return path;
  };
  const fsw::app::FswScenario hour = fsw::app::load_fsw_scenario(variant("fsw_stale_hour.toml", "0.1", "360"));
  EXPECT_EQ(hour.cfg.base_period_ns, 10000000000);  // the floor: 0.1 Hz
  EXPECT_EQ(static_cast<std::int64_t>(hour.cfg.gnc.stale_limit) * hour.cfg.base_period_ns, 3600000000000);
  for (const auto& [rate, stale] : {std::pair<std::string, std::string>{"0.1", "361"}, {"", "36001"}, {"1000", "3600001"}}) {
    const std::string path = variant("fsw_stale_" + stale + ".toml", rate, stale);
    try {
      (void)fsw::app::load_fsw_scenario(path);
      ADD_FAILURE() << "accepted stale_limit = " << stale << " at rate '" << rate << "'";
    } catch (const fsw::config::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("[fsw].stale_limit = " + stale), std::string::npos) << msg;
      EXPECT_TRUE(msg.find("at most 3600 s") != std::string::npos || msg.find("[1, 3600000]") != std::string::npos)
          << msg;
    }
  }
}

// An id the scenario's [fleet] does not have is refused (it flew [fsw].rho0 without a word).
TEST(FswConfig, SpacecraftIdOutsideTheFleetIsRefused) {
  const std::string path = fleet_scenario("fsw_config_fleet_of_3.toml", "followers = 3\nradii_m = [1000, 2000, 3000]\n");
  for (const std::uint32_t id : {0u, 4u, 33u, 999u}) {
    fsw::app::FswScenario s = fsw::app::load_fsw_scenario(path);
    try {
      fsw::app::fly_as_follower(id, &s);
      ADD_FAILURE() << "accepted --spacecraft-id " << id;
    } catch (const fsw::config::ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("--spacecraft-id " + std::to_string(id) + ": not a follower"), std::string::npos) << msg;
      EXPECT_NE(msg.find("accepted: 1..3"), std::string::npos) << msg;
    }
  }
}

}  // namespace
