// Configuration of the GNC rate group: the formation-keeping law, the reconfiguration plan, the
// PD add-on, sensor limits, fault-response limits and the telecommanded parameter slews.
// Included by executive/executive.hpp (ExecutiveConfig::gnc).
#pragma once

#include <cstdint>

#include "executive/modes.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/formation_keeping/pd_addon.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "io/message_validation.hpp"

namespace fsw::executive {

// Neutral defaults: no manoeuvre until a scenario gives its numbers ([reconfiguration],
// [vehicle] and [fsw] tables; sim/scenarios/yoshimura2018_case*_sil.toml).
struct ReconfigConfig {
  bool enabled = false;          // a plan is configured (RECONFIG refused otherwise)
  double omega = 0.0;            // rad/s, leader orbital rate
  double x_i = 0.0;              // m, radial position at t = 0
  double y_i = 0.0;              // m, along-track position at t = 0
  double a_final = 0.0;          // m, target relative-orbit size (Eq. 11)
  double psi_offset = 0.0;       // rad, Eq. (36)
  double t0 = 0.0;               // s, manoeuvre start (Eq. 76)
  double tf = 0.0;               // s, manoeuvre end (Eq. 77)
  gnc::reconfiguration::VehicleParams vehicle{};
  gnc::reconfiguration::StepConfig step{};
  double max_thrust = 0.0;       // N per thruster, at most interfaces::kThrustMaxEncodableN
};

struct PdConfig {
  bool enabled = false;                      // Eq. (89) add-on in KEEP
  gnc::fk::PdGains gains{};                  // K_D kg/s, K_P kg/s^2 (the scenario's [fsw.pd])
};

struct GncConfig {
  gnc::fk::FormationKeepingConfig fk{};
  ReconfigConfig reconfig{};
  PdConfig pd{};
  io::SensorLimits limits{};
  double max_thrust = 0.01;         // N per thruster (below the bus's 16.777 mN maximum)
  // SAFE after stale_limit base periods of (monotonic) time without a valid packet.
  std::uint32_t stale_limit = 5;
  std::int64_t base_period_ns = 100000000;  // the executive's base period (it sets this)
  std::uint32_t failure_limit = 3;  // consecutive law failures before SAFE
  bool midpoint_hold = true;        // see the header comment
  // Telecommanded changes are slewed, not stepped: a 500 m step of rho0 asks the Baumgarte
  // dynamics for ~1 m/s^2 (beta * 500 m), 300 times what the thrusters give, and the uniform
  // scaling of a saturated allocation would starve the attitude of torque. Even a linear ramp
  // excites the lightly damped (zeta = 0.02) Baumgarte response with an amplitude of ~rate/omega
  // (4.5 m at 0.2 m/s), which saturates too. So the change follows a C2 quintic whose peak
  // rate is rho0_rate (parameter_profile.hpp), and its rate and acceleration are fed to the
  // law (FormationKeepingConfig::rho0_rate/rho0_accel): the constraint is then exact along the
  // whole change, with nothing left for the Baumgarte terms to correct.
  // While rho0 changes, the PCO constraint alone leaves the rate at which the follower goes
  // round the circle free, and the minimum-norm force does not keep it: after a 2 -> 1.5 km
  // change the follower circulated off the natural rate and holding the circle cost 20x the
  // force (8.6 mN mean against 0.42 mN). So the change is flown on the three-axis constraint
  // of Section IV, y = rho0(t) cos(w0 t + f0), z = rho0(t) sin(w0 t + f0), 2x = z, with w0 and f0
  // the follower's measured circulation rate and phase at the command, and the law returns to
  // the PCO constraint when the change is complete (both agree there: same circle, same rates).
  // The three-axis form takes gains rows 0-2 for the orbit, the PCO form rows 0-1: the shift
  // is harmless when all rows share one gain pair (as the scenarios and `gains` set them).
  bool rho0_change_keeps_phase = true;
  double rho0_rate = 0.2;           // m/s, peak rate of a commanded rho0 change (0: a step)
  double target_rate = 1.0;         // m/s, peak rate of a pointing-target offset change (0: a step)
  Mode initial_mode = Mode::kStandby;  // mode entered after BOOT
};

}  // namespace fsw::executive
