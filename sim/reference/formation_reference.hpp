// High-accuracy reference integration of the formation-keeping paper's Section V: the
// controlled system of Eq. (70) (or its variants) integrated with an adaptive Dormand-Prince
// 5(4) integrator with dense output at the paper's tolerances (1e-13 relative, 1e-16 absolute).
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <string>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "reference/cho2013_scenario.hpp"

namespace fsw::sim {

enum class ReferenceMode {
  kControlled,    // "cho2013": Eq. (63) control, Eq. (70) dynamics
  kUncontrolled,  // "cho2013-uncontrolled": Fig. 9
  kPd,            // "cho2013-pd": disturbance of Eq. (90) plus the PD add-on of Eq. (89)
  kThreeAxis,     // "cho2013-3c": three orbital constraints (Section IV, case 1)
};

bool parse_reference_mode(const std::string& name, ReferenceMode* mode);

struct ReferenceSample {
  double t = 0.0;
  gnc::fk::FollowerState follower;
  gnc::fk::LeaderState leader;
  gnc::fk::ControlOutput control;   // evaluated at the actual state
  gnc::Vec3 applied_force = gnc::Vec3::Zero();  // total control force applied (law + PD), ECI
  gnc::Vec3 pd_error = gnc::Vec3::Zero();       // X_ref - X (PD mode), m
};

struct ReferenceOptions {
  ReferenceMode mode = ReferenceMode::kControlled;
  double log_dt = 10.0;  // s
  std::function<void(const ReferenceSample&)> on_sample;  // called at every log time
};

struct ReferenceSummary {
  double period = 0.0;
  double duration = 0.0;
  gnc::fk::ConstraintErrors initial{};
  gnc::fk::ConstraintErrors final_errors{};
  gnc::fk::ConstraintErrors window_max{};  // max |e_i| over [1.95, 2] P_L
  double first_separation_time = std::numeric_limits<double>::quiet_NaN();  // s
  int rank_min = 99;
  int rank_max = -1;
  // Baumgarte check: max_t |phi_j(t) - phi_j^analytic(t)| / max_t |phi_j^analytic(t)|.
  std::array<double, 6> phi_rel_deviation{};
  int num_constraints = 0;
  gnc::Vec3 pd_error_mean = gnc::Vec3::Zero();  // mean X_ref - X over [1, 2] P_L
  gnc::Vec3 pd_error_max = gnc::Vec3::Zero();   // max |X_ref - X| over [1, 2] P_L
  gnc::Vec3 max_force = gnc::Vec3::Zero();
  long steps = 0;
  long evaluations = 0;
  gnc::Status worst_status = gnc::Status::kOk;
};

ReferenceSummary run_reference(const Cho2013Scenario& scenario, const ReferenceOptions& options);

// The controller configuration the scenario implies for a mode.
gnc::fk::FormationKeepingConfig controller_config(const Cho2013Scenario& s, ReferenceMode mode);

}  // namespace fsw::sim
