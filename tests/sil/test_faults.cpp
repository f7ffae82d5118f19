// [[faults]] in the lockstep SIL (fsw + sim processes, tests/sil/sil_run.sh, a private network
// namespace; SKIPs where none can be made). The scenario is cho2013_sil.toml with the faults
// appended; each faulted run is compared with its fault-free twin or with an analytical truth:
//   stuck thrusters: what the stuck slots delivered over their windows (exactly 0 while the
//     fsw commanded thrust; level x max_thrust x window for a stuck-on one);
//   sensor_dropout (N = 2): the fsw of that follower goes SAFE on stale data (its own stale
//     limit, unchanged), the other follower's run is bit for bit the fault-free one;
//   sensor_bias b (Hill frame): the law tracks the measured state, so the truth settles at the
//     formation shifted by -b: with b = (b_x, 0, 0) radial, e2 = 2x - z (Cho & Udwadia 2013,
//     Eq. 34) settles 2 b_x lower than without the bias, and e1 = |(y, z)| - rho0 where it was.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/sil_session.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using fsw::test::SilSession;

constexpr int kModeKeep = 2, kModeSafe = 4;  // fsw/interfaces/modes.hpp
constexpr double kMaxThrust = 0.01;          // [thrusters].max_thrust of cho2013_sil.toml
constexpr double kDt = 0.1;                  // 1 / [sil].rate_hz

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// cho2013_sil.toml (its paper file by absolute path) with `stale_limit` ticks and `faults`.
std::string scenario(const std::string& name, const std::string& faults, int stale_limit = 100) {
  const std::string dir = FSW_SCENARIO_DIR;
  std::string text = fsw::test::slurp(dir + "/cho2013_sil.toml");
  text = replaced(text, "paper = \"cho2013.toml\"", "paper = \"" + dir + "/cho2013.toml\"");
  text = replaced(text, "stale_limit = 100", "stale_limit = " + std::to_string(stale_limit));
  const fs::path out = fs::path(FSW_SIL_OUT_DIR) / "fault_scenarios";
  fs::create_directories(out);
  const std::string path = (out / name).string();
  std::ofstream(path) << text << "\n" << faults;
  return path;
}

// yoshimura2018_case1_sil.toml (the two-thruster reconfiguration, from t0 = 7036 s) with `faults`.
std::string reconfig_scenario(const std::string& name, const std::string& faults) {
  const fs::path out = fs::path(FSW_SIL_OUT_DIR) / "fault_scenarios";
  fs::create_directories(out);
  const std::string path = (out / name).string();
  std::ofstream(path) << fsw::test::slurp(std::string(FSW_SCENARIO_DIR) + "/yoshimura2018_case1_sil.toml") << "\n"
                      << faults;
  return path;
}

SilSession run(const std::string& name, const std::string& scenario_path, const std::string& sim_args,
               const std::string& runner_args = "") {
  return fsw::test::run_sil_session(FSW_SIL_RUN, FSW_BIN_DIR, fs::path(FSW_SIL_OUT_DIR) / name,
                                    "--scenario " + scenario_path + " " + runner_args, sim_args);
}

TEST(SilFaults, StuckThrustersDeliverTheirForcedThrustWhateverTheFswCommands) {
  // Thrusters 1..11 stuck off and thruster 0 stuck on at half thrust over [2, 7) s.
  std::string faults;
  for (int slot = 1; slot < 12; ++slot) {
    faults += "[[faults]]\nkind = \"thruster_stuck_off\"\nfollower = 1\nslot = " + std::to_string(slot) +
              "\nstart = 2.0\nend = 7.0\n";
  }
  faults += "[[faults]]\nkind = \"thruster_stuck_on\"\nfollower = 1\nslot = 0\nlevel = 0.5\nstart = 2.0\nend = 7.0\n";
  const SilSession r = run("faults_stuck", scenario("stuck.toml", faults), "--noise 0 --max-steps 100");
  FSW_SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& list = r.summary.at("faults");
  ASSERT_EQ(list.size(), 12u);
  double commanded_off = 0.0;
  for (std::size_t i = 0; i < 11; ++i) {
    const json& f = list[i];
    EXPECT_EQ(f["kind"], "thruster_stuck_off");
    EXPECT_EQ(f["delivered_impulse_N_s"].get<double>(), 0.0) << f.dump();
    EXPECT_EQ(f["impulse_change_N_s"].get<double>(), -f["commanded_impulse_N_s"].get<double>());
    commanded_off += f["commanded_impulse_N_s"].get<double>();
  }
  EXPECT_GT(commanded_off, 1e-4) << "the fsw commanded the stuck-off thrusters (else the test shows nothing)";
  const json& on = list[11];
  EXPECT_EQ(on["kind"], "thruster_stuck_on");
  EXPECT_NEAR(on["delivered_impulse_N_s"].get<double>(), 0.5 * kMaxThrust * 5.0, 0.5 * kMaxThrust * kDt);
  EXPECT_DOUBLE_EQ(on["active_from_s"].get<double>(), 2.0);
  EXPECT_NEAR(on["active_to_s"].get<double>(), 7.0, 1e-9);
  // Every activation and end is on the sim's log.
  EXPECT_NE(r.sim_log.find("sim: follower 1: fault thruster_stuck_on slot 0 active at t = 2.000 s"), std::string::npos)
      << r.sim_log;
  EXPECT_NE(r.sim_log.find("sim: follower 1: fault thruster_stuck_off slot 11 ended at t = 7.000 s"), std::string::npos);
}

// The two-thruster vehicle in RECONFIG: f1 (slot 1) stuck off over [7136, 7236) s and f2 (slot 0)
// stuck on at half thrust over [7300, 7400) s, 100 s into the manoeuvre. The fsw flies on
// (nothing on the bus tells it), and each slot delivers what the fault forces.
TEST(SilFaults, StuckThrustersOfTheTwoThrusterVehicleDeliverTheirForcedThrust) {
  constexpr double kReconfigMaxThrust = 0.01677;  // [thrusters].max_thrust of yoshimura2018_case1_sil.toml
  const std::string faults =
      "[[faults]]\nkind = \"thruster_stuck_off\"\nfollower = 1\nslot = 1\nstart = 7136.0\nend = 7236.0\n"
      "[[faults]]\nkind = \"thruster_stuck_on\"\nfollower = 1\nslot = 0\nlevel = 0.5\nstart = 7300.0\nend = 7400.0\n";
  const SilSession r = run("faults_stuck_reconfig", reconfig_scenario("stuck_reconfig.toml", faults), "--max-steps 4000");
  FSW_SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& list = r.summary.at("faults");
  ASSERT_EQ(list.size(), 2u);
  const json& off = list[0];
  EXPECT_EQ(off["slot"], 1);
  EXPECT_EQ(off["delivered_impulse_N_s"].get<double>(), 0.0) << off.dump();
  EXPECT_GT(off["commanded_impulse_N_s"].get<double>(), 1e-3) << "f1 was commanded over the window";
  EXPECT_EQ(off["impulse_change_N_s"].get<double>(), -off["commanded_impulse_N_s"].get<double>());
  const json& on = list[1];
  EXPECT_EQ(on["slot"], 0);
  EXPECT_NEAR(on["delivered_impulse_N_s"].get<double>(), 0.5 * kReconfigMaxThrust * 100.0,
              0.5 * kReconfigMaxThrust * kDt);
  EXPECT_NEAR(on["active_to_s"].get<double>(), 7400.0, 1e-9);
  EXPECT_NE(r.sim_log.find("sim: follower 1: fault thruster_stuck_off slot 1 active at t = 7136.000 s"),
            std::string::npos) << r.sim_log;
}

// A dropout of 5 s against a stale limit of 30 ticks (3 s of the fsw's wall clock; the plant
// holds each dropped step for at least dt of wall time). After the gap the fsw re-synchronises
// on the jumped step numbers (fsw/io/message_validation.hpp: 50 > max_step_gap, the 5th packet
// is accepted, the 4 before it are 4 missed steps) and flies on in SAFE.
TEST(SilFaults, SensorDropoutSendsThatFollowerSafeAndLeavesTheOtherBitForBit) {
  // The 4 packets the fsw refuses while it re-synchronises each cost a step timeout, during which
  // follower 1 gets no packet either: 1.5 s, below the 3 s stale limit (and far above a step's
  // latency, so that neither run misses a step of follower 1's).
  const std::string args = "--noise 1 --max-steps 120 --step-timeout-ms 1500";
  const std::string fleet = "[fleet]\nfollowers = 2\n\n";
  const SilSession clean = run("faults_dropout_ref", scenario("dropout_ref.toml", fleet, 30), args);
  FSW_SKIP_IF_NO_NETNS(clean);
  const SilSession r = run(
      "faults_dropout",
      scenario("dropout.toml", fleet + "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 2\nstart = 3.0\nend = 8.0\n", 30),
      args);
  ASSERT_EQ(clean.rc, 0) << clean.sim_log;
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& f1 = r.summary["followers"][0];
  const json& f2 = r.summary["followers"][1];
  const json& ref1 = clean.summary["followers"][0];
  // Follower 1: the same run bit for bit (errors, thrust, its fsw's last status).
  EXPECT_EQ(f1["errors"], ref1["errors"]);
  EXPECT_EQ(f1["thrust"], ref1["thrust"]);
  EXPECT_EQ(f1["fsw_last_status"], ref1["fsw_last_status"]);
  EXPECT_EQ(f1["fsw_last_status"]["mode"], kModeKeep);
  EXPECT_EQ(f1["faults"].size(), 0u);
  // Follower 2: 50 packets not sent, its fsw SAFE (the stale-data response), not lost.
  EXPECT_EQ(clean.summary["followers"][1]["fsw_last_status"]["mode"], kModeKeep);
  EXPECT_EQ(f2["fsw_last_status"]["mode"], kModeSafe) << f2.dump();
  EXPECT_EQ(f2["lost"], false);
  EXPECT_EQ(f2["missed_steps"], 4);  // the re-synchronisation, and nothing else
  EXPECT_EQ(f1["missed_steps"], 0);
  ASSERT_EQ(f2["faults"].size(), 1u);
  EXPECT_EQ(f2["faults"][0]["kind"], "sensor_dropout");
  EXPECT_EQ(f2["faults"][0]["packets_dropped"], 50);
  EXPECT_NE(r.sim_log.find("sim: follower 2: fault sensor_dropout active at t = 3.000 s"), std::string::npos)
      << r.sim_log;
  EXPECT_NE(r.sim_log.find("sim: follower 2: fault sensor_dropout ended at t = 8.000 s"), std::string::npos);
}

// b = (2, 0, 0) m from t = 0 over 2 P_L, paper gains alpha = beta = 0.002 (Eq. 88): the law's
// response to the bias decays as exp(-alpha t / 2) (about 2e-5 m left of 4 m at 2 P_L). The law
// also evaluates gravity at the biased position, a radial gradient 2 n^2 b_x the truth does not
// have: a steady e2'' error 2 x 2 n^2 b_x, so e2 off by about 4 n^2 b_x / beta = 4.3 mm
// (n^2 = GM / r_L^3 = 1.078e-6 s^-2; the J2 gradient and the law's mid-step evaluation add to it:
// 6.5 mm measured); e1 (along y, z) sees no radial gradient (6e-7 m measured). Tolerance 1e-2 m
// on both: 0.25 % of the 4 m the bias moves e2.
TEST(SilFaults, SensorBiasShiftsTheFormationByTheBias) {
  const std::string args = "--noise 0 --step-timeout-ms 20000";
  const SilSession clean = run("faults_bias_ref", scenario("bias_ref.toml", ""), args);
  FSW_SKIP_IF_NO_NETNS(clean);
  const SilSession r =
      run("faults_bias", scenario("bias.toml", "[[faults]]\nkind = \"sensor_bias\"\nfollower = 1\nstart = 0.0\n"
                                               "position_m = [2.0, 0.0, 0.0]\n"),
          args);
  ASSERT_EQ(clean.rc, 0) << clean.sim_log;
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const double de2 = r.summary["errors"]["e2_m"]["final"].get<double>() - clean.summary["errors"]["e2_m"]["final"].get<double>();
  const double de1 = r.summary["errors"]["e1_m"]["final"].get<double>() - clean.summary["errors"]["e1_m"]["final"].get<double>();
  EXPECT_NEAR(de2, -2.0 * 2.0, 1e-2);
  EXPECT_NEAR(de1, 0.0, 1e-2);
  EXPECT_EQ(r.summary["fsw_last_status"]["mode"], kModeKeep);
  const json& f = r.summary.at("faults").at(0);
  EXPECT_EQ(f["kind"], "sensor_bias");
  EXPECT_EQ(f["position_m"], json::array({2.0, 0.0, 0.0}));
  EXPECT_TRUE(f["end_s"].is_null());
}

}  // namespace
