// SilPlant over Plant: the formation-keeping follower of Cho & Udwadia 2013 (Section V). The
// truth record is the paper's Fig. 8 errors e1..e4 (max, max over the last 5 %, final).
#pragma once

#include "plant/plant.hpp"
#include "plant/sil_plant.hpp"

namespace fsw::sim {

// |e| statistics of one truth error over the run.
struct ErrorStats {
  double max = 0.0, last5_max = 0.0, final = 0.0;
  std::int64_t last5_samples = 0;  // 0: the run ended before its last 5 % (last5_max means nothing)
  void add(double v, bool in_last5);
  nlohmann::json json() const;
};

class FormationKeepingSilPlant final : public SilPlant {
 public:
  // rho0: the PCO radius the errors are measured against; period: P_L of Eq. (84).
  FormationKeepingSilPlant(const PlantConfig& config, const PlantState& initial, double rho0, double period);

  PlantState eci_state() const override { return plant_.state(); }
  void record_truth(std::int64_t k, std::int64_t n_steps) override;
  void record_status(const formation_fsw_status_t&) override {}
  StepUse advance(double dt, const Thrusts& thrust, bool commanded, const ThrusterOverrides& stuck) override;
  double elapsed() const override { return plant_.state().t; }
  double period() const override { return period_; }
  void print_progress(std::FILE* out, int pct, double t, std::int64_t missed, double wall_s) const override;
  void add_summary(nlohmann::json& summary) const override;
  void print_summary(std::FILE* out, const RunFigures& run) const override;

 private:
  Plant plant_;
  double rho0_;
  double period_;
  TruthErrors last_{};  // of the latest recorded state
  ErrorStats e1_, e2_, e3_, e4_;
};

}  // namespace fsw::sim
