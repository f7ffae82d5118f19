// Shared set-up for executive tests: the paper's scenario, the plant's initial state, and a
// sensor packet built from a plant state.
#pragma once

#include <cmath>
#include <cstdint>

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
  const sim::InitialConditions ic = sim::initial_conditions(sc);
  sim::PlantState s;
  s.leader_r = ic.leader_r;
  s.leader_v = ic.leader_v;
  s.X = ic.X;
  s.Xd = ic.Xd;
  s.u = ic.u;
  s.w = gnc::body_rate(ic.u, ic.ud);
  return s;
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

// RECONFIG: case 1 of Yoshimura 2018 (the defaults of ReconfigConfig / ReconfigPlantConfig).
inline executive::GncConfig reconfig_gnc_config() {
  executive::GncConfig c;
  c.reconfig.enabled = true;
  c.initial_mode = executive::Mode::kReconfig;
  return c;
}

inline sim::ReconfigPlant reconfig_plant_at_t0(double dt) {
  sim::ReconfigState s0;
  const sim::ReconfigScenario sc{};
  (void)sim::reconfig_initial_state(sim::ReconfigPlantConfig{}, sc, &s0);
  s0.t = static_cast<double>(static_cast<std::int64_t>(std::llround(sc.t0 / dt))) * dt;
  return sim::ReconfigPlant(sim::ReconfigPlantConfig{}, s0);
}

inline std::int64_t reconfig_first_step(double dt) {
  return static_cast<std::int64_t>(std::llround(sim::ReconfigScenario{}.t0 / dt));
}

}  // namespace fsw::test
