// Shared set-up for executive tests: the papers' scenarios (sim/scenarios/*.toml), the plant's
// initial state, and a sensor packet built from a plant state. The flight configuration has
// neutral defaults: every number of a law comes from a scenario file here.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "app/fsw_config.hpp"
#include "executive/gnc_cycle.hpp"
#include "gnc/attitude/quaternion.hpp"
#include "plant/plant.hpp"
#include "plant/reconfig_plant.hpp"
#include "reference/cho2013_scenario.hpp"

namespace fsw::test {

inline sim::Cho2013Scenario paper_scenario() {
  return sim::load_cho2013_scenario(sim::default_cho2013_scenario_path());
}

inline sim::PlantState initial_plant_state(const sim::Cho2013Scenario& sc) {
  return sim::plant_state(sim::initial_conditions(sc));
}

inline executive::GncConfig gnc_config(const sim::Cho2013Scenario& sc) {
  executive::GncConfig c;
  c.fk.mass = sc.mass;
  c.fk.inertia = sc.inertia;
  c.fk.j0 = sc.j0;
  c.fk.rho0 = sc.rho0;
  for (auto& g : c.fk.gains) {
    g.alpha = sc.alpha;
    g.beta = sc.beta;
  }
  c.pd.gains = {sc.kd, sc.kp};  // Eq. (89) gains of the scenario's [pd] table (Section V)
  c.initial_mode = executive::Mode::kKeep;
  return c;
}

inline formation_sensor_t sensor_from(const sim::PlantState& s, std::int64_t step, double dt) {
  formation_sensor_t m{};
  m.step = step;
  m.dt = dt;
  m.t = static_cast<double>(step) * dt;
  const gnc::Vec4 ud = 0.5 * gnc::quat_E1(s.u).transpose() * s.w;
  for (int i = 0; i < 3; ++i) {
    m.leader_r[i] = s.leader_r(i);
    m.leader_v[i] = s.leader_v(i);
    m.X[i] = s.X(i);
    m.Xd[i] = s.Xd(i);
  }
  for (int i = 0; i < 4; ++i) {
    m.u[i] = s.u(i);
    m.ud[i] = ud(i);
  }
  return m;
}

inline std::string scenario_path(const char* file) {
  const std::string cho = sim::default_cho2013_scenario_path();  // <dir>/cho2013.toml
  return cho.substr(0, cho.rfind('/') + 1) + file;
}

// RECONFIG: case 1 of Yoshimura 2018, the [reconfiguration], [vehicle] and [fsw] tables of the
// scenario file, read and mapped as fsw reads them (fsw/config, fsw/app/fsw_config).
inline executive::GncConfig reconfig_gnc_config(const char* file = "yoshimura2018_case1_sil.toml") {
  executive::GncConfig c;
  c.reconfig = app::load_fsw_scenario(scenario_path(file)).cfg.gnc.reconfig;
  c.initial_mode = executive::Mode::kReconfig;
  return c;
}

inline sim::ReconfigPlantConfig case1_plant_config() {
  sim::ReconfigPlantConfig c;
  c.omega = 6.313e-4;     // rad/s (Sec. 4)
  c.mu = 3.986004418e14;  // m^3/s^2
  c.mass = 200.0;         // kg (Sec. 4)
  c.jz = 60.0;            // kg m^2 (Sec. 4)
  c.beta1 = 0.5;          // m (Sec. 4)
  c.beta2 = -0.5;         // m (Sec. 4)
  c.max_thrust = 0.01677; // N ([thrusters].max_thrust)
  return c;
}

inline sim::ReconfigScenario case1_scenario() {
  sim::ReconfigScenario sc;
  sc.x_i = 347.3;     // m (Sec. 4)
  sc.y_i = -3939.2;   // m (Sec. 4)
  sc.a_final = 1000.0;  // m (Sec. 4)
  sc.t0 = 7036.0;     // s (Sec. 4)
  sc.tf = 18396.0;    // s (Sec. 4)
  return sc;
}

inline sim::ReconfigPlant reconfig_plant_at_t0(double dt) {
  sim::ReconfigState s0;
  const sim::ReconfigScenario sc = case1_scenario();
  (void)sim::reconfig_initial_state(case1_plant_config(), sc, &s0);
  s0.t = static_cast<double>(static_cast<std::int64_t>(std::llround(sc.t0 / dt))) * dt;
  return sim::ReconfigPlant(case1_plant_config(), s0);
}

inline std::int64_t reconfig_first_step(double dt) {
  return static_cast<std::int64_t>(std::llround(case1_scenario().t0 / dt));
}

}  // namespace fsw::test
