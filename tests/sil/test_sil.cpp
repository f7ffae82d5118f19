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
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SilRun {
  int rc = -1;
  json summary;
  json timing;
  fs::path dir;
  std::string sim_log;
};

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

SilRun run_sil(const std::string& name, const std::string& sim_args, const std::string& runner_args = "") {
  SilRun r;
  r.dir = fs::path(FSW_SIL_OUT_DIR) / name;
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  const std::string cmd = std::string(FSW_SIL_RUN) + " --quiet --bin " + FSW_BIN_DIR + " --out " +
                          r.dir.string() + " " + runner_args + " -- " + sim_args + " 2> " +
                          (r.dir / "runner.err").string();
  const int st = std::system(cmd.c_str());
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (fs::exists(r.dir / "summary.json")) r.summary = json::parse(slurp(r.dir / "summary.json"));
  if (fs::exists(r.dir / "timing.json")) r.timing = json::parse(slurp(r.dir / "timing.json"));
  r.sim_log = slurp(r.dir / "sim.log");
  return r;
}

#define SKIP_IF_NO_NETNS(run)                                                        \
  if ((run).rc == 77) {                                                              \
    GTEST_SKIP() << "no network namespace: " << slurp((run).dir / "runner.err");     \
  }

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

TEST(Sil, SameSeedAndConfigGiveBitIdenticalLogAndSummary) {
  const SilRun a = run_sil("determinism_a", "--noise 1 --max-steps 3000 --step-timeout-ms 20000");
  SKIP_IF_NO_NETNS(a);
  const SilRun b = run_sil("determinism_b", "--noise 1 --max-steps 3000 --step-timeout-ms 20000");
  ASSERT_EQ(a.rc, 0) << a.sim_log;
  ASSERT_EQ(b.rc, 0) << b.sim_log;
  EXPECT_EQ(slurp(a.dir / "summary.json"), slurp(b.dir / "summary.json"));
  const std::string la = slurp(a.dir / "sil.lcmlog");
  EXPECT_GT(la.size(), 1000u);
  EXPECT_TRUE(la == slurp(b.dir / "sil.lcmlog")) << "LCM logs differ";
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
}

}  // namespace
