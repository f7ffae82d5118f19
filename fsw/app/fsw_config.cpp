#include "app/fsw_config.hpp"

#include <cstdint>

namespace fsw::app {
namespace {

// Fallbacks for a key the scenario file leaves out, or for no file at all: the values fsw has
// always used then (those of sim/scenarios/cho2013.toml and cho2013_sil.toml, except
// stale_limit, which the SIL files raise to 100).
struct Fallback {
  double rate_hz = 10.0;                        // base rate
  double mass = 6.5;                            // kg
  std::array<double, 3> inertia{1.88, 1.88, 1.1};  // kg m^2
  double j0 = 1.0;                              // kg m^2, J0 of Eq. (19)
  double rho0 = 2000.0;                         // m
  double alpha = 0.002, beta = 0.002;           // Eq. (88) gains
  double max_thrust = 0.01;                     // N, formation-keeping allocation limit
  std::uint32_t stale_limit = 5;                // ticks
  bool midpoint_hold = true;
  double rho0_rate = 0.2, target_rate = 1.0;    // m/s
  bool pd_enabled = false;
  double pd_kd = 0.02, pd_kp = 0.5;             // Eq. (89)
  double k_angle = 1.0, k_rate = 2.0;           // Eqs. (37), (39)
  double torque_margin = 0.95;                  // Eq. (35) start-up clamp
  double reconfig_max_thrust = 0.01677;         // N, reconfiguration allocation limit
};
constexpr Fallback kFallback{};

std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(1e9 / rate_hz); }

void map_formation_keeping(const config::FswTable& f, executive::GncConfig& g) {
  auto& fk = g.fk;
  fk.mass = f.mass.value_or(kFallback.mass);
  const std::array<double, 3> inertia = f.inertia.value_or(kFallback.inertia);
  fk.inertia = gnc::Vec3(inertia[0], inertia[1], inertia[2]);
  fk.j0 = f.j0.value_or(kFallback.j0);
  fk.rho0 = f.rho0.value_or(kFallback.rho0);
  for (auto& gain : fk.gains) {
    gain.alpha = f.alpha.value_or(kFallback.alpha);
    gain.beta = f.beta.value_or(kFallback.beta);
  }
  g.max_thrust = f.max_thrust.value_or(kFallback.max_thrust);
  g.stale_limit = f.stale_limit.value_or(kFallback.stale_limit);
  g.midpoint_hold = f.midpoint_hold.value_or(kFallback.midpoint_hold);
  g.rho0_rate = f.rho0_rate.value_or(kFallback.rho0_rate);
  g.target_rate = f.target_rate.value_or(kFallback.target_rate);
}

void map_pd(const std::optional<config::FswPdTable>& pd, executive::PdConfig& p) {  // Eq. (89)
  const config::FswPdTable t = pd.value_or(config::FswPdTable{});
  p.enabled = t.enabled.value_or(kFallback.pd_enabled);
  p.gains.kd = t.kd.value_or(kFallback.pd_kd);
  p.gains.kp = t.kp.value_or(kFallback.pd_kp);
}

// Two-thruster reconfiguration (Yoshimura 2018): the plan is computed in init().
void map_reconfiguration(const config::SilScenario& s, executive::ReconfigConfig& rc) {
  const config::ReconfigurationTable& r = *s.reconfiguration;
  const config::VehicleTable& v = *s.vehicle;
  rc.enabled = true;
  rc.omega = r.omega;
  rc.x_i = r.x_initial;
  rc.y_i = r.y_initial;
  rc.a_final = r.a_final;
  rc.psi_offset = r.psi_offset_rad();
  rc.t0 = r.t0;
  rc.tf = r.tf;
  rc.vehicle.mass = v.mass;
  rc.vehicle.jz = v.jz;
  rc.vehicle.beta1 = v.beta1;
  rc.vehicle.beta2 = v.beta2;
  rc.step.gains.k_angle = s.fsw.k_angle.value_or(kFallback.k_angle);
  rc.step.gains.k_rate = s.fsw.k_rate.value_or(kFallback.k_rate);
  rc.step.torque_margin = s.fsw.torque_margin.value_or(kFallback.torque_margin);
  rc.max_thrust = s.fsw.max_thrust.value_or(kFallback.reconfig_max_thrust);
}

}  // namespace

FswScenario load_fsw_scenario(const std::string& path) {
  const config::SilScenario s = config::load_sil_scenario(path);
  FswScenario out;
  map_formation_keeping(s.fsw, out.cfg.gnc);
  map_pd(s.fsw.pd, out.cfg.gnc.pd);
  if (s.reconfiguration) map_reconfiguration(s, out.cfg.gnc.reconfig);
  out.cfg.base_period_ns = period_ns(s.fsw.rate_hz.value_or(kFallback.rate_hz));
  out.mode = s.fsw.mode;
  return out;
}

FswScenario fsw_scenario_without_file() {
  FswScenario out;
  map_formation_keeping(config::FswTable{}, out.cfg.gnc);
  map_pd(std::nullopt, out.cfg.gnc.pd);
  out.cfg.base_period_ns = period_ns(kFallback.rate_hz);
  return out;
}

}  // namespace fsw::app
