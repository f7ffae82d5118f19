// fsw/config: the [[faults]] entries of a SIL scenario (fsw/config/fault_table.hpp). Every bad
// entry is refused with the file, the entry, the key, the value and the accepted range; a good
// one is read as written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/scenario.hpp"

namespace {

namespace cfg = fsw::config;
namespace fs = std::filesystem;

// A SIL file with a fleet of two followers and the given [[faults]] text.
std::string write_faults(const std::string& name, const std::string& faults) {
  const fs::path dir = fs::temp_directory_path() / "fsw_fault_table_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << "[fleet]\nfollowers = 2\n\n" << faults;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    (void)cfg::load_sil_scenario(path);
  } catch (const cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

// The message for `faults` (written as `name`), checked against `expected` after "<file>: ".
void expect_refused(const std::string& name, const std::string& faults, const std::string& expected) {
  const std::string path = write_faults(name, faults);
  EXPECT_EQ(error_of(path), path + ": " + expected) << faults;
}

TEST(FaultTable, EveryKindIsReadAsWritten) {
  const std::string path = write_faults("good.toml",
                                        "[[faults]]\nkind = \"thruster_stuck_off\"\nfollower = 1\nslot = 3\nstart = 10.0\nend = 20.5\n"
                                        "[[faults]]\nkind = \"thruster_stuck_on\"\nfollower = 2\nslot = 11\nlevel = 0.25\nstart = 5\n"
                                        "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 2\nstart = 0.0\nend = 1.0\n"
                                        "[[faults]]\nkind = \"sensor_bias\"\nfollower = 1\nstart = 3.0\nposition_m = [1.5, -2.0, 0.0]\n");
  const cfg::SilScenario s = cfg::load_sil_scenario(path);
  ASSERT_EQ(s.faults.size(), 4u);
  EXPECT_EQ(s.faults[0].kind, cfg::FaultKind::kThrusterStuckOff);
  EXPECT_EQ(s.faults[0].follower, 1);
  EXPECT_EQ(s.faults[0].slot, 3);
  EXPECT_EQ(s.faults[0].start, 10.0);
  EXPECT_EQ(s.faults[0].end, std::optional<double>(20.5));
  EXPECT_EQ(s.faults[1].kind, cfg::FaultKind::kThrusterStuckOn);
  EXPECT_EQ(s.faults[1].level, 0.25);
  EXPECT_FALSE(s.faults[1].end.has_value());
  EXPECT_EQ(s.faults[2].kind, cfg::FaultKind::kSensorDropout);
  EXPECT_EQ(s.faults[3].kind, cfg::FaultKind::kSensorBias);
  EXPECT_EQ(s.faults[3].position_m, (std::array<double, 3>{1.5, -2.0, 0.0}));
  // The window is [start, end): active at start, not at end; without end, to the end of the run.
  EXPECT_TRUE(s.faults[0].active_at(10.0));
  EXPECT_TRUE(s.faults[0].active_at(20.4));
  EXPECT_FALSE(s.faults[0].active_at(20.5));
  EXPECT_FALSE(s.faults[0].active_at(9.9));
  EXPECT_TRUE(s.faults[1].active_at(1e9));
  EXPECT_EQ(cfg::load_sil_scenario(write_faults("none.toml", "")).faults.size(), 0u);
}

TEST(FaultTable, BadValuesNameTheEntryKeyValueAndRange) {
  const std::string off = "[[faults]]\nkind = \"thruster_stuck_off\"\nfollower = 1\nstart = 0.0\n";
  expect_refused("kind.toml", "[[faults]]\nkind = \"thruster_stuck\"\nfollower = 1\nstart = 0.0\n",
                 "[faults[0]].kind = \"thruster_stuck\": unknown fault kind (accepted: \"thruster_stuck_off\", "
                 "\"thruster_stuck_on\", \"sensor_dropout\", \"sensor_bias\")");
  expect_refused("no_kind.toml", "[[faults]]\nfollower = 1\nstart = 0.0\n",
                 "[faults[0]].kind: missing (required: \"thruster_stuck_off\", \"thruster_stuck_on\", "
                 "\"sensor_dropout\" or \"sensor_bias\")");
  // follower: 1..[fleet].followers (2 here).
  expect_refused("follower.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 3\nstart = 0.0\n",
                 "[faults[0]].follower = 3: out of range (accepted: [1, 2])");
  expect_refused("follower0.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 0\nstart = 0.0\n",
                 "[faults[0]].follower = 0: out of range (accepted: [1, 2])");
  // slot: one of the 12 thrusters of fsw/interfaces/thruster_layout.hpp.
  expect_refused("slot.toml", off + "slot = 12\n", "[faults[0]].slot = 12: out of range (accepted: [0, 11])");
  expect_refused("no_slot.toml", off, "[faults[0]].slot: missing (required: an integer, [0, 11])");
  expect_refused("slot_float.toml", off + "slot = 1.5\n",
                 "[faults[0]].slot = 1.5: wrong type, expected an integer (accepted: [0, 11])");
  // level: (0, 1] of max thrust.
  const std::string on = "[[faults]]\nkind = \"thruster_stuck_on\"\nfollower = 2\nslot = 0\nstart = 0.0\n";
  expect_refused("level0.toml", on + "level = 0.0\n", "[faults[0]].level = 0: out of range (accepted: (0, 1])");
  expect_refused("level2.toml", on + "level = 1.5\n", "[faults[0]].level = 1.5: out of range (accepted: (0, 1])");
  expect_refused("no_level.toml", on, "[faults[0]].level: missing (required: a number, (0, 1])");
  // start >= 0, end > start.
  expect_refused("start.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\nstart = -1.0\n",
                 "[faults[0]].start = -1: out of range (accepted: >= 0)");
  expect_refused("end.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\nstart = 5.0\nend = 5.0\n",
                 "[faults[0]].end = 5: out of range (accepted: > 5)");
  expect_refused("start_nan.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\nstart = nan\n",
                 "[faults[0]].start = nan: not a finite number (accepted: >= 0)");
  // position_m: three numbers, each within kMaxSensorBiasM.
  const std::string bias = "[[faults]]\nkind = \"sensor_bias\"\nfollower = 1\nstart = 0.0\n";
  expect_refused("bias_big.toml", bias + "position_m = [0.0, 100.5, 0.0]\n",
                 "[faults[0]].position_m[1] = 100.5: out of range (accepted: [-100, 100])");
  expect_refused("bias_two.toml", bias + "position_m = [1.0, 2.0]\n",
                 "[faults[0]].position_m = an array: expected an array of 3 numbers, each [-100, 100]");
  // A key of another kind is refused, not ignored.
  expect_refused("level_on_off.toml", off + "slot = 2\nlevel = 0.5\n",
                 "[faults[0]].level = 0.5: not a key of kind \"thruster_stuck_off\" (a key of thruster_stuck_on)");
  expect_refused("slot_on_dropout.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\nstart = 0.0\nslot = 1\n",
                 "[faults[0]].slot = 1: not a key of kind \"sensor_dropout\" (a key of thruster_stuck_off and "
                 "thruster_stuck_on)");
  // The entry is named by its index in the file.
  expect_refused("second.toml", off + "slot = 1\n" + on + "level = 2.0\n",
                 "[faults[1]].level = 2: out of range (accepted: (0, 1])");
}

TEST(FaultTable, OverlappingWindowsOfOneThrusterOrOneSensorKindAreRefused) {
  const auto fault = [](const std::string& kind, int follower, const std::string& extra, double start, double end) {
    return "[[faults]]\nkind = \"" + kind + "\"\nfollower = " + std::to_string(follower) + "\n" + extra +
           "start = " + std::to_string(start) + "\nend = " + std::to_string(end) + "\n";
  };
  const std::string off3 = "slot = 3\n";
  // Stuck off and stuck on on the same slot, windows intersecting.
  expect_refused("overlap_slot.toml",
                 fault("thruster_stuck_off", 1, off3, 0.0, 10.0) + fault("thruster_stuck_on", 1, off3 + "level = 1.0\n", 9.0, 20.0),
                 "[faults[1]]: its window overlaps [faults[0]] (same follower 1, thruster slot 3; accepted: disjoint "
                 "windows [start, end))");
  // An open-ended window overlaps everything after its start.
  expect_refused("overlap_open.toml",
                 "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 2\nstart = 1.0\n" +
                     fault("sensor_dropout", 2, "", 100.0, 200.0),
                 "[faults[1]]: its window overlaps [faults[0]] (same follower 2, kind \"sensor_dropout\"; accepted: "
                 "disjoint windows [start, end))");
  // Accepted: windows that only touch ([0, 10) and [10, 20)), another slot, another follower,
  // a dropout with a bias.
  const std::string ok = write_faults(
      "no_overlap.toml", fault("thruster_stuck_off", 1, off3, 0.0, 10.0) + fault("thruster_stuck_off", 1, off3, 10.0, 20.0) +
                             fault("thruster_stuck_off", 1, "slot = 4\n", 0.0, 20.0) +
                             fault("thruster_stuck_off", 2, off3, 0.0, 20.0) + fault("sensor_dropout", 1, "", 0.0, 20.0) +
                             fault("sensor_bias", 1, "position_m = [1.0, 0.0, 0.0]\n", 0.0, 20.0));
  EXPECT_EQ(error_of(ok), "");
}

TEST(FaultTable, AtMost32FaultsAndOnlyAnArrayOfTables) {
  std::string many;
  for (int i = 0; i < 33; ++i) {
    many += "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\nstart = " + std::to_string(2 * i) +
            ".0\nend = " + std::to_string(2 * i + 1) + ".0\n";
  }
  expect_refused("many.toml", many, "[[faults]]: 33 entries (accepted: at most 32)");
  expect_refused("table.toml", "[faults]\nkind = \"sensor_dropout\"\n",
                 "faults: must be an array of tables ([[faults]] entries)");
  // A --followers override below a fault's follower (the sim checks it once the fleet is known).
  const cfg::SilScenario s = cfg::load_sil_scenario(
      write_faults("two.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 2\nstart = 0.0\n"));
  EXPECT_NO_THROW(cfg::check_fault_followers(s.path, s.faults, 2));
  try {
    cfg::check_fault_followers(s.path, s.faults, 1);
    ADD_FAILURE() << "not refused";
  } catch (const cfg::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              s.path + ": [faults[0]].follower = 2: out of range (accepted: [1, 1], the run's followers)");
  }
}

// The two-thruster vehicle has f2 (slot 0) and f1 (slot 1) only: a fault of either is taken, one
// of a slot that vehicle does not have is refused.
TEST(FaultTable, ThrusterFaultsOfTheTwoThrusterVehicleNameItsTwoThrusters) {
  const fs::path dir = fs::temp_directory_path() / "fsw_fault_table_test";
  fs::create_directories(dir);
  std::ifstream in(std::string(FSW_SCENARIO_DIR) + "/yoshimura2018_case1_sil.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto with_fault = [&](int slot) {
    const std::string path = (dir / ("reconfig_fault_" + std::to_string(slot) + ".toml")).string();
    std::ofstream(path) << text << "\n[[faults]]\nkind = \"thruster_stuck_off\"\nfollower = 1\nslot = " << slot
                        << "\nstart = 0.0\n";
    return path;
  };
  for (int slot : {0, 1}) {
    const cfg::SilScenario s = cfg::load_sil_scenario(with_fault(slot));
    ASSERT_EQ(s.faults.size(), 1u);
    EXPECT_EQ(s.faults[0].slot, slot);
  }
  const std::string path = with_fault(2);
  EXPECT_EQ(error_of(path), path + ": [faults[0]].slot = 2: no such thruster on the two-thruster vehicle of "
                                   "[scenario].kind = \"reconfiguration\" (accepted there: 0 = f2, 1 = f1)");
}

}  // namespace
