#include "plant/reconfig_sil_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/hcw.hpp"
#include "interfaces/modes.hpp"

namespace fsw::sim {
namespace {

namespace rc = gnc::reconfiguration;
constexpr double kDeg = 180.0 / std::numbers::pi;

double or_zero_if_unset(double v) { return v > 1e299 ? 0.0 : v; }

}  // namespace

ReconfigSilPlant::ReconfigSilPlant(const ReconfigPlantConfig& config, const ReconfigScenario& scenario,
                                   const ReconfigState& initial, const ReconfigPlanFigures& plan)
    : plant_(config, initial), scenario_(scenario), plan_(plan), start_t_(initial.t) {}

void ReconfigSilPlant::record_truth(std::int64_t /*k*/, std::int64_t /*n_steps*/) {
  max_abs_psi_ = std::max(max_abs_psi_, std::fabs(psi()));
}

void ReconfigSilPlant::record_status(const formation_fsw_status_t& st) {
  const bool reconfig = static_cast<interfaces::Mode>(st.mode) == interfaces::Mode::kReconfig;
  if (reconfig && st.gnc_status == 0 && (st.e1 != 0.0 || st.e2 != 0.0)) {
    // RECONFIG status: e1, e2 are the raw Eq. (35) thrusts (fsw/executive/executive.cpp).
    min_raw_thrust_ = std::min({min_raw_thrust_, st.e1, st.e2});
    ++raw_samples_;
  }
  if (reconfig) ++reconfig_status_steps_;
}

StepUse ReconfigSilPlant::advance(double dt, const Thrusts& thrust, bool commanded,
                                  const ThrusterOverrides& stuck) {
  double other = 0.0;
  const ReconfigStepUse ru = plant_.advance(dt, thrust, &other, stuck);
  if (commanded) {
    const double f1 = thrust[interfaces::kReconfigSlotF1];
    const double f2 = thrust[interfaces::kReconfigSlotF2];
    min_cmd_thrust_ = std::min({min_cmd_thrust_, f1, f2});
    max_cmd_thrust_ = std::max({max_cmd_thrust_, f1, f2});
    max_other_thrust_ = std::max(max_other_thrust_, other);
  }
  StepUse use{ru.delta_v, ru.energy, ru.impulse, ru.limited};
  use.slot_impulse[interfaces::kReconfigSlotF1] = ru.f1 * dt;
  use.slot_impulse[interfaces::kReconfigSlotF2] = ru.f2 * dt;
  use.slot_as_commanded[interfaces::kReconfigSlotF1] = ru.f1_commanded * dt;
  use.slot_as_commanded[interfaces::kReconfigSlotF2] = ru.f2_commanded * dt;
  return use;
}

double ReconfigSilPlant::period() const { return 2.0 * std::numbers::pi / plant_.config().omega; }

void ReconfigSilPlant::print_progress(std::FILE* out, int pct, double t, std::int64_t missed, double wall_s) const {
  std::fprintf(out, "sim: [%3d%%] t=%8.1f s  a=%9.3f m  Psi=%+7.3f deg  missed=%lld  rtf=%.0fx\n", pct, t,
               plant_.orbit_size(), psi() * kDeg, static_cast<long long>(missed),
               wall_s > 0 ? (t - scenario_.t0) / wall_s : 0.0);
}

// Distance to the planned final state, velocities scaled by 1/Omega (m).
double ReconfigSilPlant::final_state_error() const {
  const double w = plant_.config().omega;
  const gnc::Vec4 de = plant_.state().rel - rc::to_physical(plan_.target, w);
  return std::sqrt(de(0) * de(0) + de(1) * de(1) + de(2) * de(2) / (w * w) + de(3) * de(3) / (w * w));
}

void ReconfigSilPlant::add_summary(nlohmann::json& summary) const {
  const gnc::Vec4& rel = plant_.state().rel;
  const gnc::Vec4 tgt = rc::to_physical(plan_.target, plant_.config().omega);
  summary["reconfiguration"] = {
      {"t0_s", scenario_.t0}, {"tf_s", scenario_.tf}, {"t_end_s", plant_.state().t},
      {"a_final_target_m", scenario_.a_final}, {"final_a_m", plant_.orbit_size()},
      {"final_state_m", {rel(0), rel(1), rel(2), rel(3)}},
      {"target_state_m", {tgt(0), tgt(1), tgt(2), tgt(3)}},
      {"final_state_error_m", final_state_error()},
      {"max_abs_Psi_deg", max_abs_psi_ * kDeg},
      {"final_Psi_deg", psi() * kDeg},
      {"bound_exact_deg", plan_.bound.exact * kDeg}, {"bound_estimated_deg", plan_.bound.estimated * kDeg},
      {"min_commanded_thrust_N", or_zero_if_unset(min_cmd_thrust_)},
      {"max_commanded_thrust_N", max_cmd_thrust_},
      {"max_other_thrusters_N", max_other_thrust_},
      {"min_requested_thrust_N", or_zero_if_unset(min_raw_thrust_)},
      {"requested_thrust_samples", raw_samples_},
      {"reconfig_status_steps", reconfig_status_steps_}};
}

void ReconfigSilPlant::print_summary(std::FILE* out, const RunFigures& run) const {
  std::fprintf(out,
               "sim: final orbit size %.4f m (target %.1f m), max |Psi| %.4f deg (exact bound %.4f deg)\n"
               "sim: thrust on the bus %.3e..%.3e N, raw Eq. 35 min %.3e N; latency p50 %.1f us, p99 %.1f us\n",
               plant_.orbit_size(), scenario_.a_final, max_abs_psi_ * kDeg, plan_.bound.exact * kDeg,
               or_zero_if_unset(min_cmd_thrust_), max_cmd_thrust_, or_zero_if_unset(min_raw_thrust_),
               run.latency_p50_us, run.latency_p99_us);
}

std::unique_ptr<ReconfigSilPlant> make_reconfig_sil_plant(const ReconfigPlantConfig& config,
                                                          const ReconfigScenario& scenario, double t_start,
                                                          bool coast_to_t0, std::string* error) {
  ReconfigState r0;
  rc::MinEnergyPlan plan;
  if (reconfig_initial_state(config, scenario, &r0, &plan) != gnc::Status::kOk) {
    *error = "the reconfiguration scenario has no plan (initial state)";
    return nullptr;
  }
  const gnc::Vec4 rel_at_t0 = r0.rel;  // the plan's (and the summary's target's) start state
  const double w = config.omega;
  if (coast_to_t0) {
    // Back along the coast (Eq. 5) to the start, attitude held inertially: psi_dot = -Omega.
    const rc::ReconfigurationProblem pr = reconfig_problem(config, scenario);
    r0.rel = rc::to_physical(rc::hcw_stm(w, t_start) * pr.x_initial, w);
    r0.psi = std::remainder(r0.psi + w * (r0.t - t_start), 2.0 * std::numbers::pi);
  }
  r0.t = t_start;
  ReconfigPlanFigures figures;
  // The exact attitude bound of the plan (Eq. 36, Newton-refined), for the summary.
  if (rc::attitude_bound(plan, scenario.psi_offset, figures.bound) != gnc::Status::kOk ||
      rc::elliptic_final_state(w, scenario.t0, rc::to_scaled(rel_at_t0, w), scenario.tf, scenario.a_final,
                               figures.target) != gnc::Status::kOk) {
    *error = "the reconfiguration scenario has no plan";
    return nullptr;
  }
  return std::make_unique<ReconfigSilPlant>(config, scenario, r0, figures);
}

}  // namespace fsw::sim
