#include "app/fsw_config.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "config/ranges.hpp"

namespace fsw::app {
namespace {

// Fallbacks for a key the scenario file leaves out, or for no file at all. They are the flight
// software's own design values (rates, limits, slews, tracker gains), never a vehicle's or a
// formation's numbers: mass, inertia, rho0, the Baumgarte gains and the PD gains are neutral
// (zero) unless the scenario gives them, and KEEP is refused at start-up without them
// (vehicle_numbers_missing). J0 of Eq. (19) is arbitrary (the motion does not depend on it).
struct Fallback {
  double rate_hz = 10.0;                        // base rate
  double j0 = 1.0;                              // kg m^2, J0 of Eq. (19)
  double max_thrust = 0.01;                     // N, formation-keeping allocation limit
  std::uint32_t stale_limit = 5;                // ticks
  bool midpoint_hold = true;
  double rho0_rate = 0.2, target_rate = 1.0;    // m/s
  bool pd_enabled = false;
  double k_angle = 1.0, k_rate = 2.0;           // Eqs. (37), (39)
  double torque_margin = 0.95;                  // Eq. (35) start-up clamp
  double reconfig_max_thrust = 0.01677;         // N, reconfiguration allocation limit
};
constexpr Fallback kFallback{};

// rate_hz is in config::rate_range() (checked by the scenario library, or the fallback), so the
// period is in [1 ms, 10 s] (rounded to the nanosecond).
std::int64_t period_ns(double rate_hz) { return std::llround(1e9 / rate_hz); }

// [fsw].stale_limit base periods must be at most kMaxStaleTimeS: checked here, where the rate
// the fsw flies (the file's or the fallback) is known; stale_limit x period_ns then stays below
// 3.6e12 ns (GncCycle's stale check cannot overflow).
void check_stale_time(const std::string& path, std::uint32_t stale_limit, std::int64_t base_period_ns) {
  const double stale_s = static_cast<double>(stale_limit) * static_cast<double>(base_period_ns) / 1e9;
  if (stale_s > config::kMaxStaleTimeS) {
    char why[160];
    std::snprintf(why, sizeof why, ": %u ticks of %g s are %g s (accepted: at most %g s without a sensor packet)",
                  stale_limit, static_cast<double>(base_period_ns) / 1e9, stale_s, config::kMaxStaleTimeS);
    throw config::ConfigError(path + ": [fsw].stale_limit = " + std::to_string(stale_limit) + why);
  }
}

void map_formation_keeping(const config::FswTable& f, executive::GncConfig& g) {
  auto& fk = g.fk;
  fk.mass = f.mass.value_or(0.0);
  const std::array<double, 3> inertia = f.inertia.value_or(std::array<double, 3>{});
  fk.inertia = gnc::Vec3(inertia[0], inertia[1], inertia[2]);
  fk.j0 = f.j0.value_or(kFallback.j0);
  fk.rho0 = f.rho0.value_or(0.0);
  for (auto& gain : fk.gains) {
    gain.alpha = f.alpha.value_or(0.0);
    gain.beta = f.beta.value_or(0.0);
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
  p.gains.kd = t.kd.value_or(0.0);
  p.gains.kp = t.kp.value_or(0.0);
}

// The first formation-keeping key the scenario leaves out ("" when it gives them all).
std::string first_missing_vehicle_key(const config::FswTable& f) {
  if (!f.mass) return "[fsw].mass";
  if (!f.inertia) return "[fsw].inertia";
  if (!f.rho0) return "[fsw].rho0";
  if (!f.alpha) return "[fsw].alpha";
  if (!f.beta) return "[fsw].beta";
  return "";
}

std::string first_missing_pd_key(const std::optional<config::FswPdTable>& pd) {
  if (!pd || !pd->kd) return "[fsw.pd].kd";
  if (!pd->kp) return "[fsw.pd].kp";
  return "";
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
  check_stale_time(path, out.cfg.gnc.stale_limit, out.cfg.base_period_ns);
  out.mode = s.fsw.mode;
  out.fleet = s.fleet;
  const std::string vehicle = first_missing_vehicle_key(s.fsw);
  const std::string pd = first_missing_pd_key(s.fsw.pd);
  out.keep_missing = vehicle.empty() ? "" : path + ": " + vehicle + " is missing";
  out.pd_missing = pd.empty() ? "" : path + ": " + pd + " is missing";
  return out;
}

void fly_as_follower(std::uint32_t spacecraft_id, FswScenario* sc) {
  const std::int64_t id = spacecraft_id;
  const int n = sc->fleet.followers;
  if (id >= 1 && id <= n) {
    sc->cfg.gnc.fk.rho0 = sc->fleet.rho0_of(static_cast<int>(id), sc->cfg.gnc.fk.rho0);
  } else if (sc->fleet.in_file) {
    const std::string count = std::to_string(n);
    throw config::ConfigError("--spacecraft-id " + std::to_string(id) + ": not a follower of the scenario's [fleet] " +
                              "(followers = " + count + "; accepted: 1.." + count + ")");
  }
}

FswScenario fsw_scenario_without_file() {
  FswScenario out;
  map_formation_keeping(config::FswTable{}, out.cfg.gnc);
  map_pd(std::nullopt, out.cfg.gnc.pd);
  out.cfg.base_period_ns = period_ns(kFallback.rate_hz);
  out.keep_missing = "no scenario file (-c) gives them";
  out.pd_missing = out.keep_missing;
  return out;
}

}  // namespace fsw::app
