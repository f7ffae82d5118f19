// SilPlant over ReconfigPlant: the two-thruster reconfiguration of Yoshimura 2018 (Section 4).
// The truth record is the inertial attitude Psi (Eq. 36), the thrusts on the bus, and the raw
// Eq. (35) thrusts the fsw reports in its status; the summary compares the final state with
// the plan's target and the attitude with the plan's exact bound.
#pragma once

#include <memory>
#include <string>

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "plant/reconfig_plant.hpp"
#include "plant/sil_plant.hpp"

namespace fsw::sim {

// What the summary compares the run against (both from the scenario's plan).
struct ReconfigPlanFigures {
  gnc::reconfiguration::AttitudeBound bound{};  // Eq. (36) bound, Newton-refined
  gnc::Vec4 target = gnc::Vec4::Zero();         // planned final state (scaled, leader frame)
};

class ReconfigSilPlant final : public SilPlant {
 public:
  ReconfigSilPlant(const ReconfigPlantConfig& config, const ReconfigScenario& scenario, const ReconfigState& initial,
                   const ReconfigPlanFigures& plan);

  PlantState eci_state() const override { return plant_.eci_state(); }
  void record_truth(std::int64_t k, std::int64_t n_steps) override;
  void record_status(const formation_fsw_status_t& status) override;
  StepUse advance(double dt, const Thrusts& thrust, bool commanded, const ThrusterOverrides& stuck) override;
  double elapsed() const override { return plant_.state().t - start_t_; }
  double period() const override;
  void print_progress(std::FILE* out, int pct, double t, std::int64_t missed, double wall_s) const override;
  void add_summary(nlohmann::json& summary) const override;
  void print_summary(std::FILE* out, const RunFigures& run) const override;

 private:
  double psi() const { return plant_.inertial_attitude(scenario_.psi_offset); }  // Eq. (36)
  double final_state_error() const;

  ReconfigPlant plant_;
  ReconfigScenario scenario_;
  ReconfigPlanFigures plan_;
  double start_t_;
  double max_abs_psi_ = 0.0;
  double min_cmd_thrust_ = 1e300, max_cmd_thrust_ = 0.0, max_other_thrust_ = 0.0;
  double min_raw_thrust_ = 1e300;  // Eq. (35) as solved, from the fsw's status
  std::int64_t raw_samples_ = 0, reconfig_status_steps_ = 0;
};

// The plant at t_start (the first step's time): on the plan at t0, or, with coast_to_t0, at
// t_start < t0 on the coast towards it, attitude inertially fixed (a reconfiguration started by
// telecommand). Null with *error set when the scenario has no plan.
std::unique_ptr<ReconfigSilPlant> make_reconfig_sil_plant(const ReconfigPlantConfig& config,
                                                          const ReconfigScenario& scenario, double t_start,
                                                          bool coast_to_t0, std::string* error);

}  // namespace fsw::sim
