// The SIL plant of the two-thruster reconfiguration (Yoshimura 2018): one follower about a
// leader on a circular orbit of radius R = (mu / Omega^2)^(1/3).
//   translation: the nonlinear relative motion of Eqs. (1)-(2), in-plane (z = 0), leader frame
//             (x radial, y along-track), integrated in the leader frame
//   attitude:    single axis, psi_dot = omega_z - Omega, J_z omega_z_dot = T_z (Eqs. 30-31),
//                psi the angle of the body x axis in the leader frame
//   actuators:   two thrusters along +x_b with moment arms beta1, beta2 (Eqs. 32-34):
//                force (f1 + f2) along x_b, torque T_z = beta1 f1 + beta2 f2; each thrust
//                clipped to [0, max_thrust] and held over the step (body fixed: the force
//                direction follows psi inside the step)
//   integrator:  classical RK4, a fixed number of sub-steps per control step.
// For the sensor packets the state is expressed in ECI (eci_state()): leader in the equatorial
// plane at argument theta = Omega t (theta(0) = 0, text of Eq. 75), body z along the orbit normal.
// Thruster slots on the bus: f1 is thruster 1 (+x_b, at -y_b: positive torque about z, THR_CMD_0
// signal B), f2 is thruster 0 (+x_b, at +y_b: negative torque, THR_CMD_0 signal A); the signs
// follow fsw/interfaces/thruster_layout.hpp, the moment arms are this vehicle's (+-0.5 m).
#pragma once

#include <array>

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "interfaces/thruster_layout.hpp"
#include "plant/plant.hpp"

namespace fsw::sim {

// Neutral defaults: the numbers come from the scenario file ([reconfiguration], [vehicle],
// [thrusters], [sil]; sim/app/sim_setup.cpp), e.g. sim/scenarios/yoshimura2018_case1_sil.toml.
struct ReconfigPlantConfig {
  double omega = 0.0;              // rad/s, leader orbital rate
  double mu = 0.0;                 // m^3/s^2
  double mass = 0.0;               // kg
  double jz = 0.0;                 // kg m^2
  double beta1 = 0.0;              // m, moment arm of thruster 1 (> 0)
  double beta2 = 0.0;              // m, moment arm of thruster 2 (< 0)
  double max_thrust = 0.0;         // N per thruster
  int substeps = 10;               // RK4 sub-steps per control step
  double leader_radius() const;    // (mu / Omega^2)^(1/3)
};

// Leader-frame state: [x, y, xdot, ydot] (m, m/s) and the attitude.
struct ReconfigState {
  double t = 0.0;
  gnc::Vec4 rel = gnc::Vec4::Zero();
  double psi = 0.0;      // rad
  double psi_dot = 0.0;  // rad/s (= omega_z - Omega)
};

struct ReconfigStepUse {
  double f1 = 0.0, f2 = 0.0;  // N, applied (after clipping, or as a stuck thruster forces them)
  double f1_commanded = 0.0, f2_commanded = 0.0;  // N, what the clipped commands would have applied
  double energy = 0.0;        // |F / m|^2 dt, m^2/s^3
  double delta_v = 0.0;       // m/s
  double impulse = 0.0;       // N s
  bool limited = false;       // a thrust was clipped
};

class ReconfigPlant {
 public:
  ReconfigPlant(const ReconfigPlantConfig& config, const ReconfigState& initial);
  // Advances by dt holding the bus thrusts (slots kReconfigSlotF1/F2; the other ten thrusters
  // do not exist on this vehicle and must be zero: their sum is returned in `other`). A slot
  // `stuck` forces (sim/app/fault_injector.hpp; only F1/F2 can be) delivers its forced thrust
  // instead of its command.
  ReconfigStepUse advance(double dt, const std::array<double, interfaces::kNumThrusters>& thrust,
                          double* other = nullptr, const ThrusterOverrides& stuck = {});
  const ReconfigState& state() const { return s_; }
  const ReconfigPlantConfig& config() const { return c_; }
  // The same state in ECI (leader and follower translation, quaternion, body rate).
  PlantState eci_state() const;
  // Eq. (11) orbit size of the current relative state (HCW definition), m.
  double orbit_size() const;
  // Eq. (36): Psi = theta + psi + psi_offset, wrapped to (-pi, pi].
  double inertial_attitude(double psi_offset) const;

 private:
  ReconfigPlantConfig c_;
  ReconfigState s_;
};

// Initial state of the paper's run: the printed position at t = 0 on the leader-centred
// ellipse (Sec. 4; xdot = Omega y / 2, ydot = -2 Omega x), coasted to t0 with Eq. (5), the
// attitude on the reference direction psi_d(t0) and inertially fixed (omega_z = 0, Sec. 4).
struct ReconfigScenario {  // neutral defaults; from [reconfiguration]
  double x_i = 0.0, y_i = 0.0;        // m at t = 0
  double a_final = 0.0;               // m
  double psi_offset = 0.0;            // rad
  double t0 = 0.0, tf = 0.0;          // s
};
// plan_out (optional) receives the scenario's plan the state was taken from.
gnc::Status reconfig_initial_state(const ReconfigPlantConfig& c, const ReconfigScenario& sc,
                                   ReconfigState* out,
                                   gnc::reconfiguration::MinEnergyPlan* plan_out = nullptr);
// The scenario's planning problem (state at t = 0, target size, Eq. 36 offset).
gnc::reconfiguration::ReconfigurationProblem reconfig_problem(const ReconfigPlantConfig& c,
                                                              const ReconfigScenario& sc);

}  // namespace fsw::sim
