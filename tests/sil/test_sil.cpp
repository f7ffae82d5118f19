// Lockstep SIL tests: the fsw and sim programs as separate processes, in a private network
// namespace (tests/sil/sil_run.sh), thruster commands as CAN frames on the LCM-carried loopback
// bus (the SocketCAN variant runs in the qemu guest, tests/vm). They SKIP, saying why, where a
// network namespace cannot be created (not root, no iproute2).
#include <gtest/gtest.h>
#include <lcm/eventlog.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/sil_session.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using SilRun = fsw::test::SilSession;
using fsw::test::slurp;

SilRun run_sil(const std::string& name, const std::string& sim_args, const std::string& runner_args = "") {
  return fsw::test::run_sil_session(FSW_SIL_RUN, FSW_BIN_DIR, fs::path(FSW_SIL_OUT_DIR) / name, runner_args, sim_args);
}

#define SKIP_IF_NO_NETNS(run) FSW_SKIP_IF_NO_NETNS(run)

double last5(const json& s, const char* e) { return s["errors"][e]["max_abs_last_5pct"].get<double>(); }

long count_log_events(const fs::path& p) {
  lcm_eventlog_t* log = lcm_eventlog_create(p.c_str(), "r");
  if (log == nullptr) return -1;
  long n = 0;
  while (lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(log)) {
    ++n;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  return n;
}

TEST(Sil, PaperScenarioLockstep10HzMeetsTheAccuracyTarget) {
  // Generous step timeout: a loaded CI machine must not turn into missed steps.
  const SilRun r = run_sil("paper_10hz", "--noise 0 --step-timeout-ms 20000");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& s = r.summary;
  EXPECT_EQ(s["steps_done"], s["steps_planned"]);
  EXPECT_EQ(s["missed_steps"], 0);
  EXPECT_FALSE(s["fsw_lost"].get<bool>());
  EXPECT_EQ(s["fsw_last_status"]["gnc_failures"], 0);
  EXPECT_EQ(s["fsw_last_status"]["sensor_rejected"], 0);
  EXPECT_EQ(s["fsw_last_status"]["mode"], 2);  // KEEP throughout
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 2.0 * s["period_s"].get<double>(), 0.1);
  // Issue target over the last 5 % of 2 P_L: |e1|, |e2| <= 1e-5 m, e3 <= 1e-4 deg.
  EXPECT_LE(last5(s, "e1_m"), 1e-5);
  EXPECT_LE(last5(s, "e2_m"), 1e-5);
  EXPECT_LE(last5(s, "e3_deg"), 1e-4);
  EXPECT_LE(last5(s, "e4"), 1e-12);
  std::printf("SIL 10 Hz, noise off: last 5%% |e1| %.3e m, |e2| %.3e m, e3 %.3e deg; rtf %.0f, latency p50 %.1f us p99 %.1f us\n",
              last5(s, "e1_m"), last5(s, "e2_m"), last5(s, "e3_deg"), r.timing["real_time_factor"].get<double>(),
              r.timing["cycle_latency_us"]["p50"].get<double>(), r.timing["cycle_latency_us"]["p99"].get<double>());
  RecordProperty("e1_last5_m", std::to_string(last5(s, "e1_m")));
  RecordProperty("e3_last5_deg", std::to_string(last5(s, "e3_deg")));
}

TEST(Sil, ControlThreadIsNamedGnc) {
  const SilRun r = run_sil("thread_name", "--noise 0 --max-steps 2000");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const std::string names = slurp(r.dir / "fsw.threads");
  EXPECT_NE((" " + names).find(" gnc "), std::string::npos) << "fsw threads: " << names;
}

TEST(Sil, FreeRunningRealTimeModeKeepsPace) {
  // 100 steps of 0.1 s at 5x real time: 2 s of wall time, one deadline every 20 ms.
  const SilRun r = run_sil("realtime", "--noise 0 --max-steps 100 --realtime 5");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  EXPECT_EQ(r.summary["mode"], "free-running");
  EXPECT_EQ(r.summary["steps_done"], 100);
  const double wall = r.timing["wall_time_s"].get<double>();
  EXPECT_GE(wall, 1.95);
  EXPECT_LT(wall, 10.0);
  std::printf("free-running at 5x: %.2f s wall, %d missed deadlines\n", wall, r.summary["missed_steps"].get<int>());
}

// Two runs that both ended cleanly with byte-identical summaries and LCM logs (a log of more
// than a few events).
void expect_identical_runs(const SilRun& a, const SilRun& b) {
  ASSERT_EQ(a.rc, 0) << a.sim_log;
  ASSERT_EQ(b.rc, 0) << b.sim_log;
  EXPECT_EQ(slurp(a.dir / "summary.json"), slurp(b.dir / "summary.json"));
  const std::string la = slurp(a.dir / "sil.lcmlog");
  EXPECT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == slurp(b.dir / "sil.lcmlog")) << "LCM logs differ";
}

TEST(Sil, SameSeedAndConfigGiveBitIdenticalLogAndSummary) {
  const SilRun a = run_sil("determinism_a", "--noise 1 --max-steps 3000 --step-timeout-ms 20000");
  SKIP_IF_NO_NETNS(a);
  const SilRun b = run_sil("determinism_b", "--noise 1 --max-steps 3000 --step-timeout-ms 20000");
  expect_identical_runs(a, b);
}

// Events per channel in an LCM log.
std::map<std::string, long> log_channels(const fs::path& p) {
  std::map<std::string, long> n;
  lcm_eventlog_t* log = lcm_eventlog_create(p.c_str(), "r");
  if (log == nullptr) return n;
  while (lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(log)) {
    ++n[std::string(ev->channel, static_cast<std::size_t>(ev->channellen))];
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(log);
  return n;
}

// By default step k closes on command set k and the fsw status of step k-1 (--status-lag 1:
// the fsw sends status k-1 before it receives packet k, so the status datagram is off the
// step's critical path); after the last step the runner waits for the last status. Every status
// still reaches the plant and the log block of its own step, so the former rule (--status-lag 0:
// step k closes on status k) gives the same log and summary, byte for byte. RECONFIG with
// sensor noise: its plant uses every step's status (the minimum raw Eq. 35 thrust, the count
// of RECONFIG statuses) and the log holds noisy packets.
TEST(Sil, PipelinedStatusGivesTheSameLogAndSummaryAsTheSameStepRule) {
  const std::string scenario = std::string("--scenario ") + FSW_SCENARIO_DIR + "/yoshimura2018_case1_sil.toml";
  const char* args = "--noise 1 --max-steps 2000 --step-timeout-ms 20000 --status-lag ";
  const SilRun same = run_sil("status_lag_0", std::string(args) + "0", scenario);
  SKIP_IF_NO_NETNS(same);
  const SilRun lagged = run_sil("status_lag_1", std::string(args) + "1", scenario);
  expect_identical_runs(same, lagged);
  // Every step's status is on the record, the last one included (packets 0..2000).
  const json& s = lagged.summary;
  EXPECT_EQ(s["steps_done"], 2000);
  EXPECT_EQ(s["fsw_status_missing"], 0);
  EXPECT_EQ(log_channels(lagged.dir / "sil.lcmlog")["FSW_STATUS"], 2001);
  // Periods: packet k -> packet k+1 for k < 2000; closings: every step.
  EXPECT_EQ(lagged.timing["fleet"]["step_us"]["samples"], 2000);
  EXPECT_EQ(lagged.timing["fleet"]["close_us"]["samples"], 2001);
  std::printf("step period p50: status k %.1f us, status k-1 %.1f us (close %.1f us, %.1f us)\n",
              same.timing["fleet"]["step_us"]["p50"].get<double>(), lagged.timing["fleet"]["step_us"]["p50"].get<double>(),
              same.timing["fleet"]["close_us"]["p50"].get<double>(), lagged.timing["fleet"]["close_us"]["p50"].get<double>());
}

// A follower whose command sets come but whose status never does (--deaf-status-of: the sim does
// not listen to it): under either rule each step waits out the step timeout for the status it
// waits for (status k, or status k-1 and after the last step status n), counted per follower as
// fsw_status_missing; the thrust is applied (not a missed step), and a fleet follower heard from
// (its frames) is not LOST. 8 steps, 500 ms timeout (a live follower is never silent that long,
// even on a loaded machine): 9 statuses missing, at least 8 timeouts waited out.
TEST(Sil, AStatusThatNeverComesIsWaitedForUntilTheTimeoutAndCounted) {
  for (const char* lag : {"0", "1"}) {
    const SilRun r = run_sil(std::string("status_deaf_") + lag,
                             std::string("--noise 0 --max-steps 8 --step-timeout-ms 500 --deaf-status-of 1 --status-lag ") + lag);
    SKIP_IF_NO_NETNS(r);
    ASSERT_EQ(r.rc, 0) << r.sim_log;
    const json& s = r.summary;
    EXPECT_EQ(s["steps_done"], 8) << "lag " << lag;
    EXPECT_EQ(s["missed_steps"], 0) << "lag " << lag;
    EXPECT_EQ(s["fsw_status_missing"], 9) << "lag " << lag;
    EXPECT_FALSE(s.contains("fsw_last_status")) << "lag " << lag;
    EXPECT_GE(r.timing["wall_time_s"].get<double>(), 8 * 0.500) << "lag " << lag;
  }
  const SilRun fleet = run_sil("status_deaf_fleet", "--noise 0 --max-steps 8 --step-timeout-ms 500 --deaf-status-of 2",
                               "--followers 2");
  ASSERT_EQ(fleet.rc, 0) << fleet.sim_log;
  const json& f = fleet.summary["followers"];
  EXPECT_EQ(f[0]["fsw_status_missing"], 0);
  EXPECT_EQ(f[1]["fsw_status_missing"], 9);
  EXPECT_FALSE(f[1]["lost"].get<bool>());
  EXPECT_EQ(f[1]["missed_steps"], 0);
  EXPECT_TRUE(fleet.summary["fleet"]["lost"].empty());
}

TEST(Sil, SensorNoiseOnErrorsStayBoundedAndAreReported) {
  const SilRun r = run_sil("noise_on", "--noise 1 --duration-periods 0.5 --step-timeout-ms 20000");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& s = r.summary;
  EXPECT_EQ(s["missed_steps"], 0);
  // Noise of 3 cm / 2.5 mm/s (1 sigma) enters the law directly (no filter): the errors settle
  // at the centimetre level, the pointing at the sub-degree level.
  EXPECT_LT(last5(s, "e1_m"), 0.3);
  EXPECT_LT(last5(s, "e2_m"), 0.6);
  EXPECT_LT(last5(s, "e3_deg"), 2.0);
  std::printf("SIL 10 Hz, noise on (0.5 P_L): last 5%% |e1| %.3e m, |e2| %.3e m, e3 %.3e deg\n",
              last5(s, "e1_m"), last5(s, "e2_m"), last5(s, "e3_deg"));
}

TEST(Sil, Eq90DisturbanceIsAppliedAndErrorsStayBounded) {
  const SilRun r = run_sil("disturbance", "--noise 0 --disturbance 1 --max-steps 6000");
  SKIP_IF_NO_NETNS(r);
  const SilRun ref = run_sil("no_disturbance", "--noise 0 --disturbance 0 --max-steps 6000");
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  ASSERT_EQ(ref.rc, 0) << ref.sim_log;
  EXPECT_TRUE(r.summary["disturbance"].get<bool>());
  const double d = r.summary["errors"]["e1_m"]["final"].get<double>() -
                   ref.summary["errors"]["e1_m"]["final"].get<double>();
  EXPECT_GT(std::fabs(d), 1e-9) << "the disturbance must change the trajectory";
  EXPECT_LT(last5(r.summary, "e1_m"), 0.05);
  EXPECT_LT(last5(r.summary, "e3_deg"), 1.0);
}

TEST(Sil, PdAddonHoldsTheConstraintErrorsUnderTheEq90Disturbance) {
  // fsw --pd 1 (Eq. 89, K_D = 0.02 kg/s, K_P = 0.5 kg/s^2) against the Eq. (90) disturbance
  // over 2 P_L: by then the start-up transient of the Eq. (86) initial errors has decayed
  // (at 0.5 P_L it is still ~3e-3 m with or without the PD). The same closed loop in process
  // (tests/executive/test_pd_addon.cpp) gives, over the last 5 %, |e1| 2.9e-4 m and |e2|
  // 5.8e-4 m with the PD off and 7.7e-6 m, 1.5e-5 m with it on; this run measured the same
  // 7.7e-6 m and 1.5e-5 m. The bounds sit a factor 4 above that and 10 below the PD-off level.
  const SilRun r = run_sil("pd_addon", "--noise 0 --disturbance 1 --step-timeout-ms 20000",
                           "--fsw-arg --pd --fsw-arg 1");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& s = r.summary;
  EXPECT_EQ(s["steps_done"], s["steps_planned"]);
  EXPECT_EQ(s["missed_steps"], 0);
  EXPECT_EQ(s["fsw_last_status"]["gnc_failures"], 0);
  EXPECT_EQ(s["fsw_last_status"]["mode"], 2);  // KEEP throughout
  EXPECT_LT(last5(s, "e1_m"), 3e-5);
  EXPECT_LT(last5(s, "e2_m"), 5e-5);
  EXPECT_LT(last5(s, "e3_deg"), 1e-4);
  std::printf("SIL 10 Hz, Eq. (90) disturbance, PD add-on on (2 P_L): last 5%% |e1| %.3e m, |e2| %.3e m, e3 %.3e deg\n",
              last5(s, "e1_m"), last5(s, "e2_m"), last5(s, "e3_deg"));
}

TEST(Sil, FswDeathIsDetectedAndTheRecordStaysReadable) {
  const SilRun r = run_sil("fsw_killed", "--noise 0 --step-timeout-ms 200", "--kill-fsw-after 3");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 4) << "sim must report the lost fsw with status 4\n" << r.sim_log;
  ASSERT_FALSE(r.summary.is_null()) << "summary must be written";
  EXPECT_TRUE(r.summary["fsw_lost"].get<bool>());
  EXPECT_GE(r.summary["missed_steps"].get<int>(), 20);  // [sil].max_consecutive_missed in a row
  EXPECT_LT(r.summary["steps_done"].get<long>(), r.summary["steps_planned"].get<long>());
  EXPECT_NE(r.sim_log.find("fsw lost"), std::string::npos);
  EXPECT_GT(count_log_events(r.dir / "sil.lcmlog"), 100);
  // A run lost before its last 5 % has no last-5 % figure: said so, never a perfect-looking 0.
  EXPECT_EQ(r.summary["errors"]["e1_m"]["last_5pct_steps"].get<long>(), 0);
  EXPECT_NE(r.sim_log.find("errors over the last 5%: not reached"), std::string::npos) << r.sim_log;
}

// RECONFIG: the two-thruster reconfiguration of Yoshimura 2018 (fsw --mode from the scenario's
// [fsw].mode = "reconfig"), full manoeuvre [t0, tf] in lockstep on the nonlinear plant.
// Bounds, from the reference run on the same nonlinear plant (docs/reconfiguration.md,
// open-loop guidance, dt = 0.1 s): final orbit size 999.923 m (case 1) and 999.644 m (case 2):
// the HCW-planned input misses by the plant's nonlinearity, mostly as along-track phase
// (final state error 0.66 m and 4.5 m); the SIL adds only the 1 nN thrust quantisation of the
// bus and the ECI round trip of the attitude. Asserted: |a - 1000| <= 0.5 m (case 1), 1 m
// (case 2), i.e. 3-6x the nonlinear miss. Attitude: the reference run's simulated max |Psi|
// equals the exact bound of the plan (35.177 deg, 50.768 deg) to 1e-8 deg; Table 1 prints
// 35.2 and 50.8 deg. Asserted: max |Psi| <= Table 1 + 0.1 deg (margin for the start-up
// transient, when the clamped tracker lags the reference for a few seconds), and >= the exact
// bound - 0.1 deg (the manoeuvre does sweep the attitude out to the bound).
struct ReconfigExpect {
  const char* scenario;
  double a_tol_m;
  double state_err_m;   // final state error bound
  double table_bound_deg;
  double energy;        // Eq. 41 over [t0, tf] (docs/reconfiguration.md)
  long steps;
};

void check_reconfig_run(const SilRun& r, const ReconfigExpect& e) {
  const json& s = r.summary;
  ASSERT_TRUE(s.contains("reconfiguration")) << r.sim_log;
  const json& rc = s["reconfiguration"];
  EXPECT_EQ(s["steps_planned"].get<long>(), e.steps);
  EXPECT_EQ(s["steps_done"], s["steps_planned"]);
  EXPECT_EQ(s["missed_steps"], 0);
  EXPECT_FALSE(s["fsw_lost"].get<bool>());
  EXPECT_EQ(s["fsw_last_status"]["gnc_failures"], 0);
  EXPECT_EQ(s["fsw_last_status"]["sensor_rejected"], 0);
  EXPECT_EQ(s["fsw_last_status"]["saturations"], 0);
  EXPECT_EQ(s["fsw_last_status"]["mode"], 1);  // RECONFIG -> STANDBY at tf
  EXPECT_EQ(rc["reconfig_status_steps"].get<long>(), e.steps);  // RECONFIG for the whole run
  // Thrusts: the raw Eq. (35) request (status of every step) and the set on the bus.
  EXPECT_EQ(rc["requested_thrust_samples"].get<long>(), e.steps);
  EXPECT_GT(rc["min_requested_thrust_N"].get<double>(), 0.0);
  EXPECT_GE(rc["min_commanded_thrust_N"].get<double>(), 0.0);
  EXPECT_LE(rc["max_commanded_thrust_N"].get<double>(), 0.01677);
  EXPECT_EQ(rc["max_other_thrusters_N"].get<double>(), 0.0);
  EXPECT_EQ(s["thrust"]["limited_steps"], 0);
  // Orbit.
  const double a = rc["final_a_m"].get<double>();
  EXPECT_NEAR(a, 1000.0, e.a_tol_m);
  EXPECT_LT(rc["final_state_error_m"].get<double>(), e.state_err_m);
  EXPECT_NEAR(s["thrust"]["energy_m2_s3"].get<double>(), e.energy, 0.01 * e.energy);
  // Attitude.
  const double psi_max = rc["max_abs_Psi_deg"].get<double>();
  EXPECT_LE(psi_max, e.table_bound_deg + 0.1);
  EXPECT_GE(psi_max, rc["bound_exact_deg"].get<double>() - 0.1);
  // Mode events, as the other modes'.
  const std::string fsw_log = slurp(r.dir / "fsw.log");
  EXPECT_NE(fsw_log.find("mode STANDBY -> RECONFIG (command)"), std::string::npos) << fsw_log;
  EXPECT_NE(fsw_log.find("mode RECONFIG -> STANDBY (manoeuvre complete)"), std::string::npos) << fsw_log;
  std::printf("SIL RECONFIG %s: %ld steps, final a %.4f m (state error %.3f m), max |Psi| %.4f deg "
              "(exact %.4f, Table 1 %.1f), raw thrust min %.3e N, bus thrust %.3e..%.3e N, missed %d, rtf %.0f\n",
              e.scenario, s["steps_done"].get<long>(), a, rc["final_state_error_m"].get<double>(), psi_max,
              rc["bound_exact_deg"].get<double>(), e.table_bound_deg, rc["min_requested_thrust_N"].get<double>(),
              rc["min_commanded_thrust_N"].get<double>(), rc["max_commanded_thrust_N"].get<double>(),
              s["missed_steps"].get<int>(), r.timing["real_time_factor"].get<double>());
  ::testing::Test::RecordProperty("final_a_m", std::to_string(a));
  ::testing::Test::RecordProperty("max_abs_Psi_deg", std::to_string(psi_max));
}

TEST(Sil, ReconfigCase1FullManoeuvreLockstep) {
  const SilRun r = run_sil("reconfig_case1", "--noise 0 --step-timeout-ms 20000",
                           std::string("--scenario ") + FSW_SCENARIO_DIR + "/yoshimura2018_case1_sil.toml");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  // Table 1: 11360 s at 10 Hz; J over [t0, tf] = 1.3468e-5 m^2/s^3.
  check_reconfig_run(r, {"case 1", 0.5, 2.0, 35.2, 1.3468e-5, 113600});
}

TEST(Sil, ReconfigCase2FullManoeuvreLockstep) {
  const SilRun r = run_sil("reconfig_case2", "--noise 0 --step-timeout-ms 20000",
                           std::string("--scenario ") + FSW_SCENARIO_DIR + "/yoshimura2018_case2_sil.toml");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  // Table 1: 7965 s; J = 2.5038e-5 m^2/s^3; thrust peaks at 16.75 mN, just under the bus limit.
  check_reconfig_run(r, {"case 2", 1.0, 9.0, 50.8, 2.5038e-5, 79650});
}

TEST(Sil, ReconfigSensorNoiseIsToleratedShortHorizon) {
  // Attitude noise 1e-5 rad and rate noise 1e-7 rad/s enter the tracker directly: the torque
  // noise (about 6e-4 N m) stays inside the feasible interval, so no negative thrust is asked
  // for and no law fails. 3000 steps (300 s) include the start-up clamp.
  const SilRun r = run_sil("reconfig_noise", "--noise 1 --max-steps 3000 --step-timeout-ms 20000",
                           std::string("--scenario ") + FSW_SCENARIO_DIR + "/yoshimura2018_case1_sil.toml");
  SKIP_IF_NO_NETNS(r);
  ASSERT_EQ(r.rc, 0) << r.sim_log;
  const json& s = r.summary;
  EXPECT_TRUE(s["noise"].get<bool>());
  EXPECT_EQ(s["steps_done"], 3000);
  EXPECT_EQ(s["missed_steps"], 0);
  EXPECT_EQ(s["fsw_last_status"]["gnc_failures"], 0);
  EXPECT_EQ(s["fsw_last_status"]["sensor_rejected"], 0);
  EXPECT_EQ(s["fsw_last_status"]["mode"], 3);  // still RECONFIG
  EXPECT_GT(s["reconfiguration"]["min_requested_thrust_N"].get<double>(), 0.0);
  EXPECT_LE(s["reconfiguration"]["max_abs_Psi_deg"].get<double>(), 35.3);
}

}  // namespace
