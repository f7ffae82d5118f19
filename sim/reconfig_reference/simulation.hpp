// Closed-loop simulation of the two-thruster reconfiguration: translation (HCW, Eq. 3, or the
// nonlinear relative dynamics, Eqs. 1-2) and the single-axis attitude (Eqs. 30-31) with the
// tracker and allocation of the flight library in the loop; optional shrinking-horizon
// re-planning from noisy measurements.
#pragma once

#include <cstdint>
#include <functional>

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace reconfig_sim {

enum class Plant { kHcw, kNonlinear };
enum class InitialRate {
  kInertiallyFixed,  // omega_z(t0) = 0 ("no angular velocity", Sec. 4): psi_dot = -Omega
  kMatched,          // psi_dot(t0) = psi_d_dot(t0)
};

struct SimConfig {
  double omega = 0.0;
  fsw::gnc::Vec4 initial_state = fsw::gnc::Vec4::Zero();  // physical, at t = 0
  double a_final = 0.0;
  double psi_offset = 0.0;  // rad
  double t0 = 0.0;
  double tf = 0.0;
  double dt = 0.1;          // s
  Plant plant = Plant::kHcw;
  bool ideal_actuation = false;  // apply u_d(t) directly (no attitude loop)
  InitialRate initial_rate = InitialRate::kInertiallyFixed;
  int replan_every = 0;           // steps between re-plans; 0 = open loop
  double replan_min_horizon = 150.0;  // s; no re-plan closer than this to tf
  double sigma_pos = 0.0;         // m, 1-sigma per axis of the position measurement
  double sigma_vel = 0.0;         // m/s, 1-sigma per axis of the velocity measurement
  std::uint64_t seed = 1;
  bool nav_filter = true;         // re-plan from the Kalman estimate (false: raw measurement)
  double nav_sigma_acc = 2e-6;    // m/s^2, filter process noise
  fsw::gnc::reconfiguration::StepConfig step{};
  fsw::gnc::reconfiguration::VehicleParams vehicle{};
  double leader_radius = 0.0;     // m, nonlinear plant only
  double mu = 0.0;                // m^3/s^2, nonlinear plant only
};

struct SimRow {
  double t, x, y, xd, yd, psi, Psi, ux, uy, f1, f2;
};

struct SimResult {
  fsw::gnc::Status status = fsw::gnc::Status::kOk;
  fsw::gnc::reconfiguration::MinEnergyPlan plan{};     // initial plan
  fsw::gnc::reconfiguration::AttitudeBound bound{};    // of the initial plan
  fsw::gnc::Vec4 target = fsw::gnc::Vec4::Zero();      // physical final state aimed at
  fsw::gnc::Vec4 final_state = fsw::gnc::Vec4::Zero(); // physical state reached at tf
  double J_plan = 0.0;        // Eq. (41), closed form of the initial plan
  double J_applied = 0.0;     // trapezoid quadrature of |u_applied|^2 over the run
  double final_a = 0.0;       // m, Eq. (11) of the final state
  double final_state_error = 0.0;  // m, |[dx, dy, dxdot/Omega, dydot/Omega]|
  double min_thrust = 0.0;    // N, min over steps of the raw Eq. (35) thrusts
  long negative_steps = 0;    // steps where Eq. (35) asked for a negative thrust
  long limited_steps = 0;     // steps where the start-up torque clamp was active
  double last_limited_t = 0.0;  // s, last time the clamp was active
  double max_abs_Psi = 0.0;   // rad, simulated attitude bound (Eq. 36)
  double Psi0 = 0.0;          // rad, Psi of the reference at t0 (Eq. 75 residual)
  int replans = 0;
  long steps = 0;
};

SimResult simulate(const SimConfig& cfg, const std::function<void(const SimRow&)>& on_row = {});

}  // namespace reconfig_sim
