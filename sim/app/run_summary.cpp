#include "app/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <vector>

namespace fsw::sim {
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                           std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

nlohmann::json distribution(const char* what, const std::vector<double>& v) {
  return {{"what", what}, {"samples", v.size()}, {"p50", percentile(v, 0.50)}, {"p99", percentile(v, 0.99)},
          {"max", max_of(v)}};
}

nlohmann::json last_status(const formation_fsw_status_t& s) {
  return {{"step", s.step}, {"mode", s.mode},
          {"sensor_accepted", s.sensor_accepted}, {"sensor_rejected", s.sensor_rejected},
          {"gnc_failures", s.gnc_failures}, {"saturations", s.saturations},
          {"can_tx_errors", s.can_tx_errors}, {"mode_changes", s.mode_changes},
          {"e1_m", s.e1}, {"e2_m", s.e2}, {"e3_deg", s.e3_deg}, {"e4", s.e4}};
}

double real_time_factor(const SilPlant& plant, const RunRecord& r) {
  return r.wall_s > 0 ? plant.elapsed() / r.wall_s : 0.0;
}

}  // namespace

nlohmann::json run_summary(const RunDescription& d, const SilPlant& plant, const RunRecord& r) {
  nlohmann::json summary;
  summary["scenario"] = d.scenario_path;
  summary["transport"] = d.can == "lcm" ? "lcm-loopback" : "socketcan:" + d.can;
  summary["mode"] = d.free_running ? "free-running" : "lockstep";
  summary["rate_hz"] = d.rate_hz;
  summary["steps_planned"] = d.steps_planned;
  summary["steps_done"] = r.steps_done;
  summary["sim_time_s"] = plant.elapsed();
  summary["period_s"] = plant.period();
  summary["noise"] = d.noise;
  summary["disturbance"] = d.disturbance;
  summary["seed"] = d.seed;
  summary["thrust"] = {{"delta_v_m_s", r.delta_v}, {"energy_m2_s3", r.energy}, {"impulse_N_s", r.impulse},
                       {"limited_steps", r.limited_steps}};
  plant.add_summary(summary);
  summary["missed_steps"] = r.missed;
  summary["late_command_sets"] = r.late_sets;
  summary["can_frames_rejected"] = r.frames_rejected;
  summary["fsw_lost"] = r.fsw_lost;
  summary["interrupted"] = r.interrupted;
  if (r.have_status) summary["fsw_last_status"] = last_status(r.last_status);
  return summary;
}

nlohmann::json run_timing(const SilPlant& plant, const RunRecord& r) {
  nlohmann::json timing;
  timing["wall_time_s"] = r.wall_s;
  timing["heartbeats"] = r.heartbeats;
  timing["real_time_factor"] = real_time_factor(plant, r);
  timing["cycle_latency_us"] =
      distribution("sensor packet published -> last command frame received (plant side)", r.latency_us);
  if (r.have_status) timing["fsw_last_compute_ns"] = r.last_status.compute_ns;
  timing["fsw_cycle_us"] = distribution(
      "fsw tick start -> status published: inputs, GNC, CAN frames, ground telemetry (fsw side)", r.fsw_cycle_us);
  return timing;
}

void write_reports(const std::string& summary_path, const std::string& timing_path, const nlohmann::json& summary,
                   const nlohmann::json& timing) {
  if (!summary_path.empty()) std::ofstream(summary_path) << summary.dump(2) << "\n";
  if (!timing_path.empty()) std::ofstream(timing_path) << timing.dump(2) << "\n";
}

void print_done(const RunDescription& d, const SilPlant& plant, const RunRecord& r) {
  std::fprintf(stderr, "sim: done: %lld/%lld steps, sim %.1f s in %.2f s wall (rtf %.0fx), missed %lld, fsw_lost %s\n",
               static_cast<long long>(r.steps_done), static_cast<long long>(d.steps_planned), plant.elapsed(),
               r.wall_s, real_time_factor(plant, r), static_cast<long long>(r.missed), r.fsw_lost ? "yes" : "no");
  plant.print_summary(stderr, RunFigures{percentile(r.latency_us, 0.5), percentile(r.latency_us, 0.99), r.delta_v});
}

int exit_code(const RunRecord& r) {
  if (r.fsw_lost) return 4;
  if (r.interrupted) return 5;
  return 0;
}

}  // namespace fsw::sim
