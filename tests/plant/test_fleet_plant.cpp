// The fleet's plant side: follower placement on the PCO (Cho & Udwadia 2013, Eq. 34), nested
// radii and explicit states, the attitude pointed at the leader, the per-follower noise seeds,
// and the inter-follower safety record against hand-computed distances.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>
#include <vector>

#include "app/fleet_safety.hpp"
#include "app/fleet_setup.hpp"
#include "config/scenario.hpp"
#include "gnc/orbit/hill_frame.hpp"
#include "plant/plant.hpp"

namespace {

using fsw::gnc::Vec3;
constexpr double kPi = std::numbers::pi;

fsw::sim::Cho2013Scenario paper() {
  return fsw::sim::load_cho2013_scenario(fsw::sim::default_cho2013_scenario_path());
}

// The follower's Hill state (Eq. 16) relative to the leader.
void hill_of(const fsw::sim::PlantState& s, const fsw::gnc::GravityModel& g, Vec3* x, Vec3* xd) {
  const auto hf = fsw::gnc::hill_frame(fsw::gnc::leader_kinematics_j2(s.leader_r, s.leader_v, g));
  fsw::gnc::eci_to_hill(hf, s.X, s.Xd, x, xd);
}

TEST(FleetPlant, FollowerOneOfAnyPcoFleetIsThePapersFollower) {
  const auto p = paper();
  fsw::config::FleetTable fleet;
  fleet.followers = 3;
  const auto ic = fsw::sim::plant_state(fsw::sim::initial_conditions(p));
  const auto s = fsw::sim::follower_initial_state(p, fleet, 1);
  EXPECT_EQ(s.X, ic.X);
  EXPECT_EQ(s.Xd, ic.Xd);
  EXPECT_EQ(s.u, ic.u);
  EXPECT_EQ(s.w, ic.w);
}

TEST(FleetPlant, PcoFollowersSitOnTheCircleAtPhases2PiKOverN) {
  const auto p = paper();
  fsw::config::FleetTable fleet;
  fleet.followers = 4;
  const double n = p.mean_motion();
  for (int k = 1; k <= 4; ++k) {
    Vec3 x, xd;
    hill_of(fsw::sim::follower_initial_state(p, fleet, k), p.earth, &x, &xd);
    const Vec3 e = x - p.position_error_hill, ed = xd - p.velocity_error_hill;
    const double phi = 2.0 * kPi * (k - 1) / 4.0;
    // Eq. 34: |(y, z)| = rho0, 2x = z; and the rate constraints y y' + z z' = 0, 2x' = z'.
    EXPECT_NEAR(std::hypot(e(1), e(2)), p.rho0, 1e-6) << k;
    EXPECT_NEAR(2.0 * e(0) - e(2), 0.0, 1e-6) << k;
    EXPECT_NEAR(e(1) * ed(1) + e(2) * ed(2), 0.0, 1e-6) << k;
    EXPECT_NEAR(2.0 * ed(0) - ed(2), 0.0, 1e-9) << k;
    EXPECT_NEAR(std::hypot(ed(1), ed(2)), p.rho0 * n, 1e-9) << k;  // on the circle at n_L
    EXPECT_NEAR(std::remainder(std::atan2(e(2), e(1)) - phi, 2.0 * kPi), 0.0, 1e-9) << k;
  }
}

TEST(FleetPlant, FollowersOtherThanThePapersPointBodyZAtTheLeader) {
  const auto p = paper();
  fsw::config::FleetTable fleet;
  fleet.followers = 3;
  for (int k = 2; k <= 3; ++k) {
    const auto s = fsw::sim::follower_initial_state(p, fleet, k);
    const auto e = fsw::sim::truth_errors(s, p.rho0, p.earth);
    EXPECT_LT(e.e3_deg, 1e-9) << k;
    EXPECT_LT(std::fabs(e.e4), 1e-12) << k;
    // The body rate keeps z on the line of sight: d/dt of the body-frame line of sight is 0 in
    // its transverse components at t = 0 (l_b' = T l' - w x l_b, both from the state).
    const fsw::gnc::Mat3 T = fsw::gnc::quat_T(s.u);
    const Vec3 lb = T * (s.leader_r - s.X);
    const Vec3 lbd = T * (s.leader_v - s.Xd) - s.w.cross(lb);
    EXPECT_NEAR(lbd(0) / lb.norm(), 0.0, 1e-12) << k;
    EXPECT_NEAR(lbd(1) / lb.norm(), 0.0, 1e-12) << k;
  }
}

TEST(FleetPlant, NestedRadiiAndExplicitStatesAreHonoured) {
  const auto p = paper();
  fsw::config::FleetTable nested;
  nested.followers = 2;
  nested.placement = fsw::config::Placement::kNested;
  nested.radii_m = {1000.0, 3000.0};
  nested.phases_deg = {90.0, 90.0};
  for (int k = 1; k <= 2; ++k) {
    Vec3 x, xd;
    hill_of(fsw::sim::follower_initial_state(p, nested, k), p.earth, &x, &xd);
    const Vec3 e = x - p.position_error_hill;
    EXPECT_NEAR(std::hypot(e(1), e(2)), nested.radii_m[k - 1], 1e-6);
    EXPECT_NEAR(std::atan2(e(2), e(1)), kPi / 2.0, 1e-9);
  }
  fsw::config::FleetTable ex;
  ex.followers = 1;
  ex.placement = fsw::config::Placement::kExplicit;
  ex.hill_states = {{{10.0, 20.0, 30.0, 0.1, 0.2, 0.3}}};
  Vec3 x, xd;
  hill_of(fsw::sim::follower_initial_state(p, ex, 1), p.earth, &x, &xd);
  EXPECT_NEAR((x - Vec3(10, 20, 30)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((xd - Vec3(0.1, 0.2, 0.3)).norm(), 0.0, 1e-9);
}

TEST(FleetPlant, NoiseSeedsAreIndependentOfTheFleetSize) {
  // Follower 1 keeps the scenario seed (single-follower runs unchanged); the others differ from
  // it and from each other, and depend only on (seed, k).
  EXPECT_EQ(fsw::sim::follower_seed(20130101, 1), 20130101u);
  std::vector<std::uint64_t> seen;
  for (int k = 1; k <= 32; ++k) {
    const auto s = fsw::sim::follower_seed(20130101, k);
    for (auto o : seen) EXPECT_NE(s, o) << k;
    seen.push_back(s);
    EXPECT_EQ(s, fsw::sim::follower_seed(20130101, k));
  }
  EXPECT_NE(fsw::sim::follower_seed(1, 2), fsw::sim::follower_seed(2, 2));
}

TEST(FleetSafety, MinimumDistancePairAndKeepOutEntries) {
  fsw::sim::FleetSafety s(3, 10.0, nullptr);
  s.record(0.0, {Vec3(0, 0, 0), Vec3(30, 0, 0), Vec3(0, 40, 0)});   // pairs 30, 40, 50
  EXPECT_DOUBLE_EQ(s.last_min(), 30.0);
  s.record(1.0, {Vec3(0, 0, 0), Vec3(6, 8, 0), Vec3(0, 40, 0)});    // 1-2 at 10: not inside (< 10)
  s.record(2.0, {Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(0, 40, 0)});    // 1-2 at 5: enters
  s.record(3.0, {Vec3(0, 0, 0), Vec3(0, 3, 0), Vec3(0, 40, 0)});    // still inside: no new event
  s.record(4.0, {Vec3(0, 0, 0), Vec3(0, 30, 0), Vec3(0, 40, 0)});   // leaves; 2-3 at 10
  s.record(5.0, {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 40, 0)});    // 1-2 enters again
  const auto j = s.json();
  EXPECT_DOUBLE_EQ(j["min_distance_m"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["min_distance_t_s"].get<double>(), 5.0);
  EXPECT_EQ(j["min_distance_pair"][0], 1);
  EXPECT_EQ(j["min_distance_pair"][1], 2);
  ASSERT_EQ(j["keep_out_event_count"], 2);
  EXPECT_DOUBLE_EQ(j["keep_out_events"][0]["t_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["keep_out_events"][0]["distance_m"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(j["keep_out_events"][1]["t_s"].get<double>(), 5.0);
}

}  // namespace

namespace {

// A scenario file holding only `text` (every other table absent: its defaults).
std::string fleet_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/fleet_" + name + ".toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  return path;
}

std::string error_of(const std::string& name, const std::string& text) {
  try {
    (void)fsw::config::load_sil_scenario(fleet_file(name, text));
  } catch (const fsw::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FleetTable, ParsesEachPlacementAndRefusesBadEntriesNamingTheKey) {
  EXPECT_EQ(fsw::config::load_sil_scenario(fleet_file("absent", "[sil]\nrate_hz = 10.0\n")).fleet.followers, 1);
  const auto n = fsw::config::load_sil_scenario(
                     fleet_file("nested", "[fleet]\nfollowers = 2\nplacement = \"nested\"\nradii_m = [1000, 3000.5]\nkeep_out_m = 50\n"))
                     .fleet;
  EXPECT_EQ(n.followers, 2);
  EXPECT_EQ(n.placement, fsw::config::Placement::kNested);
  EXPECT_DOUBLE_EQ(n.rho0_of(2, 2000.0), 3000.5);
  EXPECT_DOUBLE_EQ(n.keep_out_m, 50.0);
  const auto p = fsw::config::load_sil_scenario(fleet_file("pco", "[fleet]\nfollowers = 4\n")).fleet;
  EXPECT_DOUBLE_EQ(p.phase_of(3), std::numbers::pi);
  EXPECT_DOUBLE_EQ(p.rho0_of(3, 2000.0), 2000.0);
  EXPECT_NE(error_of("many", "[fleet]\nfollowers = 33\n").find("[fleet].followers"), std::string::npos);
  EXPECT_NE(error_of("zero", "[fleet]\nfollowers = 0\n").find("[fleet].followers"), std::string::npos);
  EXPECT_NE(error_of("ring", "[fleet]\nplacement = \"ring\"\n").find("[fleet].placement"), std::string::npos);
  EXPECT_NE(error_of("count", "[fleet]\nfollowers = 3\nplacement = \"nested\"\nradii_m = [1000, 2000]\n")
                .find("[fleet].radii_m"),
            std::string::npos);
  EXPECT_NE(error_of("nan", "[fleet]\nfollowers = 1\nradii_m = [nan]\n").find("[fleet].radii_m"), std::string::npos);
  EXPECT_NE(error_of("explicit", "[fleet]\nfollowers = 1\nplacement = \"explicit\"\nhill_states = [[1, 2, 3]]\n")
                .find("[fleet].hill_states"),
            std::string::npos);
  EXPECT_NE(error_of("unknown", "[fleet]\nfolowers = 3\n").find("[fleet].folowers"), std::string::npos);
}

}  // namespace
