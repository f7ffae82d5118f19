// The formation-keeping paper's scenario (Section V), read from sim/scenarios/cho2013.toml.
#pragma once

#include <string>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/types.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "plant/plant.hpp"

namespace fsw::sim {

struct Cho2013Scenario {
  gnc::GravityModel earth;
  double leader_radius = 0.0;
  double raan_rad = 0.0;
  double inclination_rad = 0.0;
  double arg_latitude_rad = 0.0;
  double mass = 0.0;
  gnc::Vec3 inertia = gnc::Vec3::Zero();
  double j0 = 1.0;
  double rho0 = 0.0;
  gnc::Vec3 position_error_hill = gnc::Vec3::Zero();
  gnc::Vec3 velocity_error_hill = gnc::Vec3::Zero();
  gnc::Vec4 u0 = gnc::Vec4::Zero();
  gnc::Vec4 ud0 = gnc::Vec4::Zero();
  double alpha = 0.0;
  double beta = 0.0;
  double disturbance_fd = 0.0;
  double kd = 0.0;
  double kp = 0.0;
  double duration_periods = 2.0;
  double rel_tol = 1e-13;
  double abs_tol = 1e-16;

  double mean_motion() const;  // n_L = sqrt(GM / r_L^3), Eq. (84)
  double period() const;       // P_L = 2 pi / n_L, Eq. (84)
};

// Parsed and checked by fsw/config; throws config::ConfigError (a std::runtime_error) naming
// the file, key, value and accepted range on a missing or malformed entry.
Cho2013Scenario load_cho2013_scenario(const std::string& path);

// The scenario file shipped with the project (path fixed at configure time).
std::string default_cho2013_scenario_path();

// Initial leader state (ascending node, circular speed) and follower state (Eqs. 85-87).
struct InitialConditions {
  gnc::Vec3 leader_r, leader_v;
  gnc::Vec3 hill_x, hill_xd;  // follower's Hill state with the sensor errors (Eq. 86)
  gnc::Vec3 X, Xd;            // Eq. (87)
  gnc::Vec4 u, ud;            // Eq. (88)
};
InitialConditions initial_conditions(const Cho2013Scenario& s);

// The plant's state at those initial conditions (body rate from u, u' by Eq. 20).
inline PlantState plant_state(const InitialConditions& ic) {
  PlantState s;
  s.leader_r = ic.leader_r;
  s.leader_v = ic.leader_v;
  s.X = ic.X;
  s.Xd = ic.Xd;
  s.u = ic.u;
  s.w = gnc::body_rate(ic.u, ic.ud);
  return s;
}

}  // namespace fsw::sim
