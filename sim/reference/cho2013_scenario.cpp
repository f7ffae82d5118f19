#include "reference/cho2013_scenario.hpp"

#include <cmath>
#include <numbers>

#include "config/scenario.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

gnc::Vec3 vec3(const std::array<double, 3>& a) { return gnc::Vec3(a[0], a[1], a[2]); }
gnc::Vec4 vec4(const std::array<double, 4>& a) { return gnc::Vec4(a[0], a[1], a[2], a[3]); }

}  // namespace

double Cho2013Scenario::mean_motion() const {
  return std::sqrt(earth.gm / (leader_radius * leader_radius * leader_radius));
}

double Cho2013Scenario::period() const { return 2.0 * std::numbers::pi / mean_motion(); }

std::string default_cho2013_scenario_path() { return FSW_SCENARIO_DIR "/cho2013.toml"; }

Cho2013Scenario load_cho2013_scenario(const std::string& path) {
  const config::PaperScenario p = config::load_paper_scenario(path);
  Cho2013Scenario s;
  s.earth.gm = p.earth.gm;
  s.earth.radius = p.earth.radius;
  s.earth.j2 = p.earth.j2;
  s.leader_radius = p.leader.radius;
  s.raan_rad = p.leader.raan_deg * kDeg;
  s.inclination_rad = p.leader.inclination_deg * kDeg;
  s.arg_latitude_rad = p.leader.argument_of_latitude_deg * kDeg;
  s.mass = p.follower.mass;
  s.inertia = vec3(p.follower.inertia);
  s.j0 = p.follower.j0;
  s.rho0 = p.formation.rho0;
  s.position_error_hill = vec3(p.formation.position_error_hill);
  s.velocity_error_hill = vec3(p.formation.velocity_error_hill);
  s.u0 = vec4(p.attitude.u);
  s.ud0 = vec4(p.attitude.ud);
  s.alpha = p.control.alpha;
  s.beta = p.control.beta;
  s.disturbance_fd = p.pd.disturbance_fd;
  s.kd = p.pd.kd;
  s.kp = p.pd.kp;
  s.duration_periods = p.run.duration_periods;
  s.rel_tol = p.run.rel_tol;
  s.abs_tol = p.run.abs_tol;
  return s;
}

InitialConditions initial_conditions(const Cho2013Scenario& s) {
  InitialConditions ic;
  const double n = s.mean_motion();
  const double cO = std::cos(s.raan_rad), sO = std::sin(s.raan_rad);
  const double ci = std::cos(s.inclination_rad), si = std::sin(s.inclination_rad);
  const double cu = std::cos(s.arg_latitude_rad), su = std::sin(s.arg_latitude_rad);
  // Perifocal-free circular orbit: radial and along-track unit vectors at argument of latitude u.
  const gnc::Vec3 radial(cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si);
  const gnc::Vec3 along(-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si);
  ic.leader_r = s.leader_radius * radial;
  ic.leader_v = n * s.leader_radius * along;

  // Eq. (85) corrected (see the scenario file) plus the sensor errors of Eq. (86).
  ic.hill_x = gnc::Vec3(0.0, s.rho0, 0.0) + s.position_error_hill;
  ic.hill_xd = gnc::Vec3(0.5 * s.rho0 * n, 0.0, s.rho0 * n) + s.velocity_error_hill;

  // Eq. (87) via Eq. (16) and its derivative, with the leader's exact J2 Hill-frame rates.
  const gnc::HillFrame hill =
      gnc::hill_frame(gnc::leader_kinematics_j2(ic.leader_r, ic.leader_v, s.earth));
  gnc::hill_to_eci(hill, ic.hill_x, ic.hill_xd, &ic.X, &ic.Xd);
  ic.u = s.u0;
  ic.ud = s.ud0;
  return ic;
}

}  // namespace fsw::sim
