#include "app/sim_setup.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <numbers>

#include "app/fleet_setup.hpp"
#include "gnc/attitude/quaternion.hpp"
#include "plant/formation_keeping_sil_plant.hpp"
#include "plant/reconfig_sil_plant.hpp"

namespace fsw::sim {
namespace {

ReconfigPlantConfig reconfig_plant_config(const config::SilScenario& f) {
  ReconfigPlantConfig p;
  p.omega = f.reconfiguration->omega;
  p.mu = f.reconfiguration->mu;
  p.mass = f.vehicle->mass;
  p.jz = f.vehicle->jz;
  p.beta1 = f.vehicle->beta1;
  p.beta2 = f.vehicle->beta2;
  p.max_thrust = f.thrusters.max_thrust;
  p.substeps = f.sil.substeps;
  return p;
}

ReconfigScenario reconfig_scenario(const config::ReconfigurationTable& r) {
  ReconfigScenario sc;
  sc.x_i = r.x_initial;
  sc.y_i = r.y_initial;
  sc.a_final = r.a_final;
  sc.psi_offset = r.psi_offset_rad();
  sc.t0 = r.t0;
  sc.tf = r.tf;
  return sc;
}

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buf[160];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// Reconfiguration: the first step k0 (at t0, or at start_t) and the last (at tf).
bool plan_manoeuvre_steps(const ReconfigScenario& r, double start_t, StepPlan* p, std::string* error) {
  p->k0 = static_cast<std::int64_t>(std::llround(r.t0 / p->dt));
  if (std::fabs(static_cast<double>(p->k0) * p->dt - r.t0) > 1e-9 * (1.0 + r.t0)) {
    *error = format("t0 = %.6f s is not a multiple of the step %.6f s", r.t0, p->dt);
    return false;
  }
  if (start_t >= 0.0) {
    if (!(start_t < r.t0)) {
      *error = format("--start-t %.3f must be before t0 = %.3f s", start_t, r.t0);
      return false;
    }
    p->k0 = static_cast<std::int64_t>(std::llround(start_t / p->dt));
  }
  p->n_steps = static_cast<std::int64_t>(std::llround(r.tf / p->dt)) - p->k0;
  return true;
}

// Follower k (1-based) of Cho & Udwadia 2013 at its initial state (follower 1 of the paper's
// single-follower scenario: Eqs. 85-88).
std::unique_ptr<SilPlant> formation_keeping_plant(const SimScenario& s, int k) {
  PlantConfig pc;
  pc.earth = s.paper.earth;
  pc.mass = s.paper.mass;
  pc.inertia = s.paper.inertia;
  pc.max_thrust = s.file.thrusters.max_thrust;
  pc.thrust_scale_error = s.file.thrusters.scale_error;
  pc.thrust_misalignment_a = s.file.thrusters.misalignment_a_rad;
  pc.thrust_misalignment_b = s.file.thrusters.misalignment_b_rad;
  pc.substeps = s.file.sil.substeps;
  pc.disturbance = s.file.sil.disturbance;
  pc.disturbance_fd = s.paper.disturbance_fd;
  pc.disturbance_rate = s.paper.mean_motion();
  return std::make_unique<FormationKeepingSilPlant>(pc, follower_initial_state(s.paper, s.fleet, k),
                                                    s.fleet.rho0_of(k, s.paper.rho0), s.paper.period());
}

}  // namespace

SimScenario load_sim_scenario(const std::string& path) {
  SimScenario s;
  s.file = config::load_sil_scenario(path);
  s.fleet = s.file.fleet;
  const auto nonzero = [](const auto& v) { return std::any_of(v.begin(), v.end(), [](double x) { return x != 0.0; }); };
  const auto& th = s.file.thrusters;
  if (s.reconfig() && nonzero(th.scale_error)) {
    throw config::ConfigError(path + ": [thrusters].scale_error: only the formation-keeping plant applies it");
  }
  if (s.reconfig() && (nonzero(th.misalignment_a_rad) || nonzero(th.misalignment_b_rad))) {
    throw config::ConfigError(path + ": [thrusters].misalignment_a_rad/_b_rad: only the formation-keeping plant applies it");
  }
  if (s.reconfig()) {
    s.rplant = reconfig_plant_config(s.file);
    s.rscenario = reconfig_scenario(*s.file.reconfiguration);
  } else {
    s.paper = load_cho2013_scenario(s.file.paper_path());
  }
  return s;
}

PlantSetup build_plant(const SimScenario& s, double start_t, std::int64_t max_steps) {
  PlantSetup out;
  StepPlan& p = out.steps;
  p.dt = 1.0 / s.file.sil.rate_hz;
  const double period = s.reconfig() ? 2.0 * std::numbers::pi / s.rplant.omega : s.paper.period();
  p.n_steps = static_cast<std::int64_t>(std::llround(s.file.sil.duration_periods * period / p.dt));
  if (s.reconfig() && !plan_manoeuvre_steps(s.rscenario, start_t, &p, &out.error)) return out;
  if (max_steps >= 0) p.n_steps = std::min(p.n_steps, max_steps);
  if (s.reconfig() && s.fleet.followers > 1) {
    out.error = "[fleet].followers > 1 needs a formation-keeping scenario (the reconfiguration vehicle flies alone)";
    return out;
  }
  if (s.reconfig()) {
    out.plant = make_reconfig_sil_plant(s.rplant, s.rscenario, static_cast<double>(p.k0) * p.dt, start_t >= 0.0,
                                        &out.error);
  } else {
    out.plant = formation_keeping_plant(s, 1);
    for (int k = 2; k <= s.fleet.followers; ++k) out.others.push_back(formation_keeping_plant(s, k));
  }
  return out;
}

}  // namespace fsw::sim
