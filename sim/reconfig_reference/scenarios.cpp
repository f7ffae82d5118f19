#include "reconfig_reference/scenarios.hpp"

#include "config/scenario.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"

namespace reconfig_sim {

fsw::gnc::Vec4 ScenarioCase::initial_physical_state() const {
  return fsw::gnc::reconfiguration::centred_ellipse_state(omega, x_i, y_i);
}

std::string case_file(const std::string& scenario_dir, int id) {
  return scenario_dir + "/yoshimura2018_case" + std::to_string(id) + "_sil.toml";
}

ScenarioCase load_case(const std::string& scenario_dir, int id) {
  const fsw::config::SilScenario s = fsw::config::load_sil_scenario(case_file(scenario_dir, id));
  if (!s.reconfiguration) {
    throw fsw::config::ConfigError(s.path + ": [reconfiguration]: missing (required for a reconfiguration case)");
  }
  const fsw::config::ReconfigurationTable& r = *s.reconfiguration;
  ScenarioCase c;
  c.id = id;
  c.omega = r.omega;
  c.mu = r.mu;
  c.x_i = r.x_initial;
  c.y_i = r.y_initial;
  c.a_final = r.a_final;
  c.psi_offset_deg = r.psi_offset_deg;
  c.t0 = r.t0;
  c.tf = r.tf;
  c.vehicle.mass = s.vehicle->mass;
  c.vehicle.jz = s.vehicle->jz;
  c.vehicle.beta1 = s.vehicle->beta1;
  c.vehicle.beta2 = s.vehicle->beta2;
  return c;
}

std::string default_scenario_dir() { return FSW_SCENARIO_DIR; }

}  // namespace reconfig_sim
