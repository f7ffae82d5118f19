// The sim's reports of a run: the JSON summary (deterministic: the same scenario and seed give
// the same file in lockstep), the JSON timing report (wall clock: real-time factor, cycle
// latency) and the closing lines on stderr.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>

#include "app/lockstep_runner.hpp"
#include "plant/sil_plant.hpp"

namespace fsw::sim {

// What the summary says about the run's set-up.
struct RunDescription {
  std::string scenario_path;
  std::string can;         // --can
  bool free_running = false;
  double rate_hz = 0.0;
  std::int64_t steps_planned = 0;
  bool noise = false;
  bool disturbance = false;
  std::uint64_t seed = 0;
};

nlohmann::json run_summary(const RunDescription& d, const SilPlant& plant, const RunRecord& r);
nlohmann::json run_timing(const SilPlant& plant, const RunRecord& r);
// Writes each file whose path is not empty.
void write_reports(const std::string& summary_path, const std::string& timing_path, const nlohmann::json& summary,
                   const nlohmann::json& timing);
// "sim: done: ..." and the plant's closing lines.
void print_done(const RunDescription& d, const SilPlant& plant, const RunRecord& r);
// The run's exit code: 4 the fsw was lost, 5 interrupted, else 0.
int exit_code(const RunRecord& r);

}  // namespace fsw::sim
