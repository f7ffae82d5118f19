// The control rate group's work, free of I/O: validate the sensor packet, run the active mode's
// law, allocate to thrusters, and produce the command set to put on the bus. No heap, no
// exceptions; every rejection and failure is counted.
//
// Sample-and-hold. The plant holds the command constant (in the body frame) over the control
// step [t, t + dt]. Evaluating the law at t would make the held force lag by half a step on
// average (the required force rotates with the orbit and the body turns by ~n_L dt). Instead the
// law is evaluated at the step's midpoint t + dt/2, on the state predicted there by a
// second-order Taylor step (gravity + the previous command for the translation, the previous
// controlled quaternion acceleration for the attitude), and the ECI force is rotated into the
// body frame with the predicted midpoint attitude. The midpoint value of a smooth command is its
// step average to O(dt^2), so the held command delivers the right impulse over the whole step.
//
// RECONFIG (Yoshimura 2018, two thrusters along +x_b, fsw/gnc/reconfiguration/): the
// minimum-energy plan (Eqs. 56-57, boundary conditions of Eqs. 61-73) is computed once in
// init() from the scenario; each cycle takes psi (angle of x_b in the leader's Hill frame, from
// the ECI quaternion and the leader's r, v) and psi_dot = omega_z - Omega_L, and runs
// controller_step() at the packet's t (the same sampling as the reference run, which holds the
// thrusts from t). f1 goes to thruster slot kReconfigSlotF1 (THR_CMD_0 signal B, +x_b at -y_b:
// positive torque about z), f2 to kReconfigSlotF2 (THR_CMD_0 signal A, +x_b at +y_b); the other
// ten thrusters are commanded zero. Above max_thrust both thrusts are scaled by one factor.
// Outside [t0, tf) the command is zero; at t >= tf the mode goes to STANDBY (manoeuvre complete).
// The attitude must be planar (body z within 1 deg of the orbit normal) and the measured leader
// rate within 1 % of the planned Omega, else the cycle counts as a law failure.
//
// PD add-on (KEEP, optional; Cho & Udwadia 2013, Eq. 89): M q'' = Q + Q^C + (Q~ + K_D e' + K_P e),
// e = q_ref - q, q_ref the undisturbed controlled trajectory of Eq. (70) from the state at KEEP
// entry. On entering KEEP the reference is set to the measured follower state; every cycle the
// force K_D e' + K_P e (translation, ECI, fk::pd_addon_force) is added to the law's force and the
// reference is advanced over the step by one classical RK4 step (4 law evaluations at the
// reference state, the leader propagated alongside from its measured state with J2 gravity).
// The reference is kept relative to the leader (X_ref - r_L, Xd_ref - v_L), so the error is
// formed without the rounding of 7e6 m positions. With midpoint_hold the error is taken at the
// step's midpoint (e + h e', e' + h (a_ref - a)) like the law itself: a force computed at t and
// held over the step would lag by dt/2, i.e. add -K_P dt/2 = -0.025 kg/s of damping, more than
// the paper's K_D = 0.02 kg/s.
#pragma once

#include <array>
#include <cstdint>

#include "executive/allocation.hpp"
#include "executive/modes.hpp"
#include "executive/parameter_profile.hpp"
#include "interfaces/thruster_layout.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/formation_keeping/hold_predictor.hpp"
#include "gnc/formation_keeping/pd_addon.hpp"
#include "gnc/formation_keeping/pd_reference.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "io/can_codec.hpp"
#include "io/message_validation.hpp"

namespace fsw::executive {

struct ReconfigConfig {
  bool enabled = false;          // a plan is configured (RECONFIG refused otherwise)
  double omega = 6.313e-4;       // rad/s (Sec. 4)
  double x_i = 347.3;            // m, radial position at t = 0 (Sec. 4)
  double y_i = -3939.2;          // m, along-track position at t = 0 (Sec. 4)
  double a_final = 1000.0;       // m (Sec. 4)
  double psi_offset = 0.0;       // rad, Eq. (36)
  double t0 = 7036.0;            // s (Sec. 4)
  double tf = 18396.0;           // s (Sec. 4)
  gnc::reconfiguration::VehicleParams vehicle{};
  gnc::reconfiguration::StepConfig step{};
  double max_thrust = 0.01677;   // N per thruster (bus maximum 16.777 mN)
};

struct ReconfigTelemetry {
  double t = 0.0;
  bool active = false;           // the law ran this cycle (t in [t0, tf))
  double psi = 0.0;              // rad, measured
  double psi_dot = 0.0;          // rad/s, measured
  gnc::reconfiguration::StepOutput law{};
  double f1 = 0.0, f2 = 0.0;     // N, commanded
};

struct PdConfig {
  bool enabled = false;                      // Eq. (89) add-on in KEEP
  gnc::fk::PdGains gains{0.02, 0.5};         // K_D kg/s, K_P kg/s^2 (Section V)
};

struct PdTelemetry {
  bool active = false;                       // the add-on ran this cycle
  gnc::Vec3 error = gnc::Vec3::Zero();       // X_ref - X at the packet's t, m (ECI)
  gnc::Vec3 error_rate = gnc::Vec3::Zero();  // Xd_ref - Xd, m/s
  gnc::Vec3 force_eci = gnc::Vec3::Zero();   // K_D e' + K_P e, N
};

struct GncConfig {
  gnc::fk::FormationKeepingConfig fk{};
  ReconfigConfig reconfig{};
  PdConfig pd{};
  io::SensorLimits limits{};
  double max_thrust = 0.01;         // N per thruster (below the bus's 16.777 mN maximum)
  std::uint32_t stale_limit = 5;    // ticks without a valid packet before SAFE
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

struct GncCounters {
  std::uint32_t sensor_accepted = 0;
  std::array<std::uint32_t, static_cast<std::size_t>(io::SensorCheck::kCount)> sensor_rejected{};
  std::uint32_t stale_ticks = 0;
  std::uint32_t gnc_failures = 0;
  std::uint32_t saturations = 0;
  std::uint32_t encode_failures = 0;
  std::uint32_t reconfig_steps = 0;           // RECONFIG cycles that ran the law
  std::uint32_t reconfig_negative = 0;        // Eq. (35) asked for a negative thrust (clipped)
  std::uint32_t reconfig_torque_limited = 0;  // start-up clamp active
  std::uint32_t pd_resets = 0;                // PD reference (re)set from the measured state
  std::uint32_t replans = 0;                  // reconfigurations planned by telecommand
  std::uint32_t replan_failures = 0;          // ... that could not be planned (command FAILED)
  std::uint32_t sensor_rejected_total() const {
    std::uint32_t n = 0;
    for (auto v : sensor_rejected) n += v;
    return n;
  }
};

struct CycleOutput {
  bool command_ready = false;   // a command set for step `step` is in `frames`
  std::int64_t step = -1;
  double t = 0.0;
  io::ThrusterCommand command{};
  std::array<io::CanFrame, interfaces::can::kThrCmdFrames> frames{};
  gnc::fk::ControlOutput law{};
  gnc::Vec3 force_eci = gnc::Vec3::Zero();
  gnc::Vec3 torque_body = gnc::Vec3::Zero();
  gnc::Vec3 force_body_for_allocation = gnc::Vec3::Zero();  // force in the held body frame
  ReconfigTelemetry reconfig{};
  PdTelemetry pd{};
};

class GncCycle {
 public:
  // Returns false if a configured reconfiguration plan cannot be computed.
  bool init(const GncConfig& config);

  // Validates and stores a packet for the next step(). Returns the verdict (counted).
  io::SensorCheck offer_sensor(const formation_sensor_t& m);
  // One control rate-group run for this tick. Uses the packet offered since the last run, if
  // any; otherwise (once packets have started) counts a stale tick and goes SAFE after
  // stale_limit consecutive ones.
  void step(std::uint64_t tick, CycleOutput* out);

  // Telecommanded parameters (control thread only). Ranges are the telecommand validator's job;
  // these refuse only values the law cannot use (non-finite, non-positive). The law's rho0 and
  // target offset move to the commanded values along SmoothProfiles while KEEP runs.
  bool set_rho0(double rho0_m);
  bool set_gains(double alpha, double beta);
  // Pointing target = the leader's centre + offset (ECI, m; Section V points at the centre).
  bool set_target_offset(const gnc::Vec3& offset_eci);
  // Plans a reconfiguration to a relative orbit of size_m lasting about duration_s from the
  // latest accepted packet (reconfig_replan.hpp) and enters RECONFIG; the thrusters stay off
  // until the planned start. Only with a reconfiguration vehicle configured, from STANDBY or
  // KEEP. Returns false (nothing changed) if no plan exists.
  bool start_reconfig(double size_m, double duration_s);
  double plan_epoch() const { return plan_epoch_; }  // mission time of the plan clock's zero

  double rho0_commanded() const { return rho0_profile_.goal()(0); }
  bool rho0_changing() const { return rho0_profile_.active(); }
  const gnc::Vec3& target_offset_commanded() const { return target_profile_.goal(); }

  ModeManager& modes() { return modes_; }
  const ModeManager& modes() const { return modes_; }
  const GncCounters& counters() const { return counters_; }
  const GncConfig& config() const { return config_; }
  const gnc::reconfiguration::MinEnergyPlan& reconfig_plan() const { return plan_; }

 private:
  void compute_keep(const gnc::Measurement& m, CycleOutput* out);
  void compute_reconfig(const gnc::Measurement& m, CycleOutput* out, io::ThrusterCommand* cmd);
  void law_failed(std::int64_t step);
  void sample_parameters(double h);  // profiles at t + h into the law's inputs
  void advance_parameters(double dt);
  // Eq. (89): the PD force for this cycle (zero if off), and the reference advanced by m.dt.
  gnc::Vec3 pd_step(const gnc::Measurement& m, double h, CycleOutput* out);

  GncConfig config_{};
  ModeManager modes_{};
  GncCounters counters_{};
  gnc::Measurement pending_{};
  bool have_pending_ = false;
  std::int64_t last_step_ = -1;
  std::uint32_t stale_run_ = 0;
  std::uint32_t failure_run_ = 0;
  gnc::fk::HeldCommand held_{};
  gnc::reconfiguration::MinEnergyPlan plan_{};
  double plan_epoch_ = 0.0;
  bool pd_active_ = false;
  gnc::fk::PdReference pd_ref_{};
  gnc::fk::ControlOutput pd_scratch_{};
  SmoothProfile<1> rho0_profile_{};
  bool phase_hold_ = false;  // a rho0 change is being flown on the three-axis constraint
  SmoothProfile<3> target_profile_{};
  gnc::fk::TargetOffset target_{};  // offset, rate, acceleration used this cycle
};

}  // namespace fsw::executive
