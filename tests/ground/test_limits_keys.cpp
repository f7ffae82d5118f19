// The console's limits file (ground/console/limits.cpp): an unknown table, telemetry point or
// threshold key is refused naming the file, the name and the nearest accepted one (edit
// distance, fsw/config/known_keys.hpp); the shipped file has only accepted names.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "console/limits.hpp"

namespace {

std::string error_of(const std::string& text) {
  ground::LimitsConfig m;
  std::string err;
  EXPECT_FALSE(m.load_string(text, &err)) << text;
  return err;
}

TEST(LimitsFile, UnknownPointKeyOrTableNamesTheNearestAccepted) {
  EXPECT_EQ(error_of("[limits.e3_dg]\nred_high = 5.0\n"),
            "limits: [limits.e3_dg]: unknown telemetry point (did you mean [limits.e3_deg]?)");
  EXPECT_EQ(error_of("[limits.e1]\nred_hihg = 200.0\n"),
            "limits: [limits.e1].red_hihg: unknown key (did you mean [limits.e1].red_high?)");
  EXPECT_EQ(error_of("[limits.e1]\nyelow_low = -20.0\n"),
            "limits: [limits.e1].yelow_low: unknown key (did you mean [limits.e1].yellow_low?)");
  EXPECT_EQ(error_of("[limit.e1]\nred_high = 200.0\n"), "limits: [limit]: unknown table (did you mean [limits]?)");
  EXPECT_EQ(error_of("x = 1\n[limits.e1]\nred_high = 1.0\n"), "limits: [x]: unknown table (did you mean [limits]?)");
  EXPECT_EQ(error_of("[followr.2.limits.e1]\nred_high = 1.0\n"),
            "limits: [followr]: unknown table (did you mean [follower]?)");
  EXPECT_EQ(error_of("[follower.2.limits.e1]\nred_hihg = 1.0\n"),
            "limits: [follower.2.limits.e1].red_hihg: unknown key (did you mean [follower.2.limits.e1].red_high?)");
  EXPECT_EQ(error_of("[follower.2.limits.e3_dg]\nred_high = 1.0\n"),
            "limits: [follower.2.limits.e3_dg]: unknown telemetry point (did you mean [follower.2.limits.e3_deg]?)");
}

TEST(LimitsFile, AFileNamesItselfAndTheShippedFileLoads) {
  const std::string path = ::testing::TempDir() + "/limits_misspelt.toml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("[limits.e1]\nred_low = -200.0\n\n[limits.cycle_max]\nred_high = 2000.0\n", f);
  std::fclose(f);
  ground::LimitsConfig m;
  std::string err;
  EXPECT_FALSE(m.load_file(path, &err));
  EXPECT_EQ(err, path + ": [limits.cycle_max]: unknown telemetry point (did you mean [limits.cycle_max_us]?)");
  EXPECT_TRUE(m.load_file(std::string(GROUND_SOURCE_DIR) + "/config/limits.toml", &err)) << err;
}

// Each key sets its own threshold, and the thresholds present ascend red_low <= yellow_low <=
// yellow_high <= red_high, every pair of them (red_low above yellow_high, or yellow_low above
// red_high, were accepted before the threshold table was one list); equal ones are allowed.
TEST(LimitsFile, EachKeySetsItsThresholdAndThePresentOnesAscend) {
  ground::LimitsConfig m;
  std::string err;
  ASSERT_TRUE(m.load_string("[limits.e1]\nred_low = -4.0\nyellow_low = -3.0\nyellow_high = 3.0\nred_high = 4.0\n", &err))
      << err;
  const ground::LimitDef& d = m.defaults().at(0);
  EXPECT_EQ(*d.red_low, -4.0);
  EXPECT_EQ(*d.yellow_low, -3.0);
  EXPECT_EQ(*d.yellow_high, 3.0);
  EXPECT_EQ(*d.red_high, 4.0);
  EXPECT_TRUE(m.load_string("[limits.e1]\nyellow_high = 2.0\nred_high = 2.0\n", &err)) << err;
  EXPECT_TRUE(m.load_string("[limits.e1]\nred_low = 5.0\n", &err)) << err;
  for (const char* bad : {"red_low = 5.0\nyellow_high = 3.0\n", "yellow_low = 5.0\nred_high = 3.0\n",
                          "red_low = 2.0\nyellow_low = 1.0\n", "yellow_high = 5.0\nred_high = 4.0\n",
                          "yellow_low = 1.0\nyellow_high = 0.5\n", "red_low = 1.0\nred_high = 0.0\n"}) {
    EXPECT_EQ(error_of(std::string("[limits.e1]\n") + bad), "limits: limits.e1: thresholds out of order") << bad;
  }
}

}  // namespace
