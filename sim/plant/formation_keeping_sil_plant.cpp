#include "plant/formation_keeping_sil_plant.hpp"

#include <algorithm>
#include <cmath>

namespace fsw::sim {

void ErrorStats::add(double v, bool in_last5) {
  const double a = std::fabs(v);
  max = std::max(max, a);
  if (in_last5) {
    last5_max = std::max(last5_max, a);
    ++last5_samples;
  }
  final = v;
}

nlohmann::json ErrorStats::json() const {
  return {{"final", final}, {"max_abs", max}, {"max_abs_last_5pct", last5_max}, {"last_5pct_steps", last5_samples}};
}

FormationKeepingSilPlant::FormationKeepingSilPlant(const PlantConfig& config, const PlantState& initial,
                                                   double rho0, double period)
    : plant_(config, initial), rho0_(rho0), period_(period) {}

void FormationKeepingSilPlant::record_truth(std::int64_t k, std::int64_t n_steps) {
  last_ = truth_errors(plant_.state(), rho0_, plant_.config().earth);
  const bool in_last5 = k >= n_steps - n_steps / 20;
  e1_.add(last_.e1, in_last5);
  e2_.add(last_.e2, in_last5);
  e3_.add(last_.e3_deg, in_last5);
  e4_.add(last_.e4, in_last5);
}

StepUse FormationKeepingSilPlant::advance(double dt, const Thrusts& thrust, bool /*commanded*/,
                                          const ThrusterOverrides& stuck) {
  return plant_.advance(dt, thrust, stuck);
}

void FormationKeepingSilPlant::print_progress(std::FILE* out, int pct, double t, std::int64_t missed,
                                              double wall_s) const {
  std::fprintf(out, "sim: [%3d%%] t=%8.1f s  e1=%+.3e m  e2=%+.3e m  e3=%.3e deg  missed=%lld  rtf=%.0fx\n", pct,
               t, last_.e1, last_.e2, last_.e3_deg, static_cast<long long>(missed), wall_s > 0 ? t / wall_s : 0.0);
}

void FormationKeepingSilPlant::add_summary(nlohmann::json& summary) const {
  summary["errors"] = {{"e1_m", e1_.json()}, {"e2_m", e2_.json()}, {"e3_deg", e3_.json()}, {"e4", e4_.json()}};
}

void FormationKeepingSilPlant::print_summary(std::FILE* out, const RunFigures& run) const {
  if (e1_.last5_samples == 0) {
    // A run that ended early (fsw lost, --max-steps) never reached its last 5 %: no figure.
    std::fprintf(out, "sim: errors over the last 5%%: not reached (the run ended early); max |e1| %.3e m, |e2| %.3e m, "
                      "e3 %.3e deg over the steps flown\n",
                 e1_.max, e2_.max, e3_.max);
  } else {
    std::fprintf(out, "sim: errors over the last 5%%: |e1| <= %.3e m, |e2| <= %.3e m, e3 <= %.3e deg, |e4| <= %.1e\n",
                 e1_.last5_max, e2_.last5_max, e3_.last5_max, e4_.last5_max);
  }
  std::fprintf(out, "sim: latency p50 %.1f us, p99 %.1f us; delta-v %.4f m/s\n", run.latency_p50_us,
               run.latency_p99_us, run.delta_v);
}

}  // namespace fsw::sim
