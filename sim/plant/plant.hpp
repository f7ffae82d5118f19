// The SIL plant: truth dynamics of the leader and one follower.
//   translation (ECI): two-body + J2 (fsw::gnc::gravity_j2, Eq. 15), optional Eq. (90) disturbance
//   attitude: rigid body, quaternion u (scalar first, ECI -> body, Eq. 42) and body rate omega,
//             u' = 1/2 E1(u)^T omega (Eq. 20 inverted), J omega' = tau - omega x J omega
//   actuators: the 12 thrusters of fsw/interfaces/thruster_layout.hpp, thrust limited to
//             [0, max_thrust], scaled by (1 + thrust_scale_error), along directions tilted by
//             the misalignment angles, held constant (body frame) over the control step; a
//             stuck thruster (ThrusterOverrides) delivers its forced thrust instead
//   integrator: classical RK4 with a fixed number of sub-steps per control step (quaternion
//             renormalised after each sub-step).
// Not flight code: it may allocate, but it does not need to.
#pragma once

#include <array>
#include <cstdint>

#include "gnc/common/types.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "interfaces/thruster_layout.hpp"

namespace fsw::sim {

struct PlantConfig {
  gnc::GravityModel earth{};
  double mass = 6.5;
  gnc::Vec3 inertia = gnc::Vec3(1.88, 1.88, 1.1);
  double max_thrust = 0.01;   // N per thruster
  // Thruster i delivers (1 + thrust_scale_error[i]) times its limited command ([thrusters].scale_error).
  std::array<double, interfaces::kNumThrusters> thrust_scale_error{};
  // Thruster i's force direction tilted by thrust_misalignment_a[i] then _b[i] (rad) about the
  // two body axes after its nominal axis, cyclically ([thrusters].misalignment_a_rad/_b_rad).
  std::array<double, interfaces::kNumThrusters> thrust_misalignment_a{};
  std::array<double, interfaces::kNumThrusters> thrust_misalignment_b{};
  int substeps = 10;          // RK4 sub-steps per control step
  bool disturbance = false;   // Eq. (90)
  double disturbance_fd = 2.418e-6;  // N
  double disturbance_rate = 0.0;     // rad/s, n_L of Eq. (84)
};

struct PlantState {
  double t = 0.0;
  gnc::Vec3 leader_r = gnc::Vec3::Zero();
  gnc::Vec3 leader_v = gnc::Vec3::Zero();
  gnc::Vec3 X = gnc::Vec3::Zero();
  gnc::Vec3 Xd = gnc::Vec3::Zero();
  gnc::Vec4 u = gnc::Vec4(1, 0, 0, 0);
  gnc::Vec3 w = gnc::Vec3::Zero();   // body rate, rad/s
};

using ThrusterArray = std::array<double, interfaces::kNumThrusters>;

// Thrusters whose delivered thrust is forced whatever their command (a stuck-off thruster: 0; a
// stuck-on one: level x max_thrust; sim/app/fault_injector.hpp): thrust[i] replaces, for
// thruster i with forced[i], what the limited and scaled command would have delivered.
struct ThrusterOverrides {
  std::array<bool, interfaces::kNumThrusters> forced{};
  ThrusterArray thrust{};  // N
};

struct StepUse {          // what one step's thrust cost
  double delta_v = 0.0;   // |F_net| / m * dt, m/s
  double energy = 0.0;    // |F_net / m|^2 * dt, m^2/s^3 (the papers' integral of u^T u)
  double impulse = 0.0;   // sum of thrusts * dt, N s
  bool limited = false;   // a thrust was clipped to [0, max_thrust]
  ThrusterArray slot_impulse{};      // delivered by each thruster, N s
  ThrusterArray slot_as_commanded{}; // what each would have delivered without an override, N s
};

class Plant {
 public:
  Plant(const PlantConfig& config, const PlantState& initial);
  // Advances by dt holding the thrusts (N, one per thruster), with the overridden thrusters forced.
  StepUse advance(double dt, const std::array<double, interfaces::kNumThrusters>& thrust,
                  const ThrusterOverrides& overrides = {});
  const PlantState& state() const { return s_; }
  gnc::Vec4 quaternion_rate() const;  // u' = 1/2 E1^T omega
  const PlantConfig& config() const { return c_; }

 private:
  struct Deriv;
  interfaces::Wrench delivered_wrench(const std::array<double, interfaces::kNumThrusters>& thrust) const;
  PlantConfig c_;
  PlantState s_;
  bool misaligned_ = false;
  std::array<gnc::Vec3, interfaces::kNumThrusters> direction_{};  // delivered force directions, body
};

// The paper's Fig. 8 errors evaluated on the truth state (target = the leader's centre).
struct TruthErrors {
  double e1 = 0.0;      // m
  double e2 = 0.0;      // m
  double e3_deg = 0.0;  // deg
  double e4 = 0.0;
};
TruthErrors truth_errors(const PlantState& s, double rho0, const gnc::GravityModel& earth);

// Unit vector d tilted by angle a about body axis k+1 and b about k+2 (mod 3), k the axis of
// d: the rotation by the vector theta = a e_{k+1} + b e_{k+2} (perpendicular to d, Rodrigues):
// d' = cos|theta| d + sin|theta| (theta / |theta|) x d.
gnc::Vec3 misaligned_direction(const gnc::Vec3& d, double a, double b);

}  // namespace fsw::sim
