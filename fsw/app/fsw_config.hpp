// The fsw's executive configuration from a scenario file (fsw/config): the [fsw], [fsw.pd],
// [reconfiguration] and [vehicle] tables mapped onto ExecutiveConfig. Every number comes from
// the file, or, for a key the file leaves out (or without a file), from the fallbacks in
// fsw_config.cpp -- never from the executive's own struct defaults.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "config/scenario.hpp"
#include "executive/executive.hpp"

namespace fsw::app {

struct FswScenario {
  executive::ExecutiveConfig cfg{};
  std::optional<std::string> mode;  // [fsw].mode, if given
  config::FleetTable fleet;         // [fleet] of the same file (absent: one follower)
  // Why KEEP cannot fly this configuration ("" if it can): the first of mass, inertia, rho0,
  // alpha, beta the scenario leaves out. Likewise for the PD add-on's kd, kp.
  std::string keep_missing;
  std::string pd_missing;
};

// Throws config::ConfigError (file, key, value, accepted range) on a bad file.
FswScenario load_fsw_scenario(const std::string& path);
// No scenario file (-c not given): the fallbacks only.
FswScenario fsw_scenario_without_file();
// Follower `spacecraft_id` of the scenario's [fleet] flies its own PCO radius where the fleet
// gives one ([fleet].radii_m); the law itself is the same for every follower and knows nothing
// of the others. An id the scenario's [fleet] table does not have (above its followers) throws
// config::ConfigError: it would fly [fsw].rho0 in a formation that has no place for it. Without
// a [fleet] table the scenario is one follower's and sim --followers N makes the fleet, so every
// id flies [fsw].rho0.
void fly_as_follower(std::uint32_t spacecraft_id, FswScenario* sc);

}  // namespace fsw::app
