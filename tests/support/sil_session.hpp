// One lockstep SIL session run by tests/sil/sil_run.sh, and what it wrote: exit status,
// summary.json, timing.json and sim.log. Shared by the SIL tests and the fleet tests.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace fsw::test {

struct SilSession {
  int rc = -1;
  nlohmann::json summary;
  nlohmann::json timing;
  std::filesystem::path dir;
  std::string sim_log;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `<sil_run> --quiet --bin <bin> --out <dir> <runner_args> -- <sim_args>` into a fresh dir;
// the runner's stderr goes to dir/runner.err.
inline SilSession run_sil_session(const std::string& sil_run, const std::string& bin, const std::filesystem::path& dir,
                                  const std::string& runner_args, const std::string& sim_args) {
  namespace fs = std::filesystem;
  SilSession r;
  r.dir = dir;
  fs::remove_all(r.dir);
  fs::create_directories(r.dir);
  const std::string cmd = sil_run + " --quiet --bin " + bin + " --out " + r.dir.string() + " " + runner_args +
                          " -- " + sim_args + " 2> " + (r.dir / "runner.err").string();
  const int st = std::system(cmd.c_str());
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (fs::exists(r.dir / "summary.json")) r.summary = nlohmann::json::parse(slurp(r.dir / "summary.json"));
  if (fs::exists(r.dir / "timing.json")) r.timing = nlohmann::json::parse(slurp(r.dir / "timing.json"));
  r.sim_log = slurp(r.dir / "sim.log");
  return r;
}

}  // namespace fsw::test

// sil_run.sh exits 77 where it cannot create a network namespace (not root, no iproute2).
#define FSW_SKIP_IF_NO_NETNS(run)                                                               \
  if ((run).rc == 77) {                                                                         \
    GTEST_SKIP() << "no network namespace: " << fsw::test::slurp((run).dir / "runner.err");     \
  }
