// The sim's set-up: the scenario file (read and checked by fsw/config) mapped onto the plant
// configurations, the step plan of the run, and the plant behind the SilPlant interface.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "config/fleet_table.hpp"
#include "config/scenario.hpp"
#include "plant/reconfig_plant.hpp"
#include "plant/sil_plant.hpp"
#include "reference/cho2013_scenario.hpp"

namespace fsw::sim {

struct SimScenario {
  config::SilScenario file;
  Cho2013Scenario paper{};          // formation keeping: the paper file ([scenario].paper)
  ReconfigPlantConfig rplant{};     // reconfiguration ([scenario].kind = "reconfiguration")
  ReconfigScenario rscenario{};
  config::FleetTable fleet{};       // [fleet]: how many followers and where (absent: one)
  bool reconfig() const { return file.scenario.is_reconfiguration(); }
};

// Throws config::ConfigError (a std::runtime_error) on a bad scenario or paper file.
SimScenario load_sim_scenario(const std::string& path);

struct StepPlan {
  double dt = 0.0;           // s
  std::int64_t k0 = 0;       // step number of the first packet
  std::int64_t n_steps = 0;  // steps advanced
};

struct PlantSetup {
  std::unique_ptr<SilPlant> plant;  // follower 1; null on failure, with `error`
  std::vector<std::unique_ptr<SilPlant>> others;  // followers 2..N of a fleet, each its own plant
  StepPlan steps{};
  std::string error;
};

// Formation keeping: [sil].duration_periods of P_L from t = 0. Reconfiguration: the manoeuvre
// [t0, tf], steps numbered from t = 0 of the paper (theta = Omega t), or from start_t >= 0
// (before t0) when given. max_steps >= 0 caps the run. A fleet ([fleet].followers = N) gets one
// FormationKeepingSilPlant per follower, placed by sim/app/fleet_setup.hpp.
PlantSetup build_plant(const SimScenario& s, double start_t, std::int64_t max_steps);

}  // namespace fsw::sim
