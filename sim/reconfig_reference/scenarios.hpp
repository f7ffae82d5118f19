// The Section 4 cases of Yoshimura 2018 as the scenario files give them
// (sim/scenarios/yoshimura2018_case{1,2,3}_sil.toml, read and checked by fsw/config).
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/allocation.hpp"

namespace reconfig_sim {

struct ScenarioCase {
  int id = 0;
  double omega = 0.0;           // rad/s, leader orbital rate
  double mu = 0.0;              // m^3/s^2
  double x_i = 0.0, y_i = 0.0;  // m, position at t = 0
  double a_final = 0.0;         // m, Eq. (11)
  double psi_offset_deg = 0.0;  // deg, Eq. (36)
  double t0 = 0.0, tf = 0.0;    // s
  fsw::gnc::reconfiguration::VehicleParams vehicle{};

  // Leader orbit radius (not given in the paper): R = (mu / Omega^2)^(1/3).
  double leader_radius() const { return std::cbrt(mu / (omega * omega)); }
  // Physical state [x, y, xdot, ydot] at t = 0 on the leader-centred ellipse (b = d = 0 in
  // Eqs. 12-13: ydot = -2 Omega x, xdot = Omega y / 2).
  fsw::gnc::Vec4 initial_physical_state() const;
};

inline constexpr int kCaseCount = 3;

// The file of case `id` (1..3) in `scenario_dir`.
std::string case_file(const std::string& scenario_dir, int id);
// Throws fsw::config::ConfigError on a bad file.
ScenarioCase load_case(const std::string& scenario_dir, int id);
// The source tree's sim/scenarios (fixed at configure time).
std::string default_scenario_dir();

inline double deg2rad(double d) { return d * std::numbers::pi / 180.0; }
inline double rad2deg(double r) { return r * 180.0 / std::numbers::pi; }

}  // namespace reconfig_sim
