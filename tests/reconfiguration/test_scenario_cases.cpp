// The reference program's cases come from the scenario files (sim/reconfig_reference/
// scenarios.hpp): they must be the numbers Yoshimura 2018 prints in Section 4.
#include <gtest/gtest.h>

#include "reconfiguration/paper_numbers.hpp"

namespace rs = reconfig_sim;

TEST(ReconfigScenarioCases, FilesGiveTheSection4Numbers) {
  for (const auto& pc : rs::kCases) {
    const rs::ScenarioCase c = rs::load_case(rs::default_scenario_dir(), pc.id);
    EXPECT_EQ(c.id, pc.id);
    EXPECT_EQ(c.omega, rs::kOmega);
    EXPECT_EQ(c.x_i, rs::kXi);
    EXPECT_EQ(c.y_i, rs::kYi);
    EXPECT_EQ(c.a_final, rs::kAf);
    EXPECT_EQ(c.psi_offset_deg, pc.psi_offset_deg);
    EXPECT_EQ(c.t0, pc.t0);
    EXPECT_EQ(c.tf, pc.tf);
    EXPECT_EQ(c.vehicle.mass, rs::kMass);
    EXPECT_EQ(c.vehicle.jz, rs::kJz);
    EXPECT_EQ(c.vehicle.beta1, rs::kBeta1);
    EXPECT_EQ(c.vehicle.beta2, rs::kBeta2);
    EXPECT_EQ(c.leader_radius(), rs::leader_radius());
    EXPECT_EQ(c.initial_physical_state(), rs::initial_physical_state());
  }
}

TEST(ReconfigScenarioCases, MissingDirectoryNamesTheFile) {
  try {
    (void)rs::load_case("/nonexistent", 2);
    ADD_FAILURE() << "loaded a missing file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/yoshimura2018_case2_sil.toml"), std::string::npos) << e.what();
  }
}
