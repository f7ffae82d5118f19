#include "reference/cho2013_scenario.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <toml++/toml.h>

#include "gnc/orbit/hill_frame.hpp"

namespace fsw::sim {
namespace {

double get(const toml::table& t, const std::string& path, const std::string& file) {
  const auto v = t.at_path(path).value<double>();
  if (!v) {
    throw std::runtime_error(file + ": missing or non-numeric '" + path + "'");
  }
  return *v;
}

template <int N>
gnc::Vec<N> get_vec(const toml::table& t, const std::string& path, const std::string& file) {
  const toml::array* a = t.at_path(path).as_array();
  if (a == nullptr || a->size() != static_cast<std::size_t>(N)) {
    throw std::runtime_error(file + ": '" + path + "' must be an array of " + std::to_string(N));
  }
  gnc::Vec<N> v;
  for (int i = 0; i < N; ++i) {
    const auto x = (*a)[static_cast<std::size_t>(i)].value<double>();
    if (!x) {
      throw std::runtime_error(file + ": '" + path + "' has a non-numeric entry");
    }
    v(i) = *x;
  }
  return v;
}

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

double Cho2013Scenario::mean_motion() const {
  return std::sqrt(earth.gm / (leader_radius * leader_radius * leader_radius));
}

double Cho2013Scenario::period() const { return 2.0 * std::numbers::pi / mean_motion(); }

std::string default_cho2013_scenario_path() { return FSW_SCENARIO_DIR "/cho2013.toml"; }

Cho2013Scenario load_cho2013_scenario(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(path + ": " + std::string(e.description()));
  }
  Cho2013Scenario s;
  s.earth.gm = get(t, "earth.gm", path);
  s.earth.radius = get(t, "earth.radius", path);
  s.earth.j2 = get(t, "earth.j2", path);
  s.leader_radius = get(t, "leader.radius", path);
  s.raan_rad = get(t, "leader.raan_deg", path) * kDeg;
  s.inclination_rad = get(t, "leader.inclination_deg", path) * kDeg;
  s.arg_latitude_rad = get(t, "leader.argument_of_latitude_deg", path) * kDeg;
  s.mass = get(t, "follower.mass", path);
  s.inertia = get_vec<3>(t, "follower.inertia", path);
  s.j0 = get(t, "follower.j0", path);
  s.rho0 = get(t, "formation.rho0", path);
  s.position_error_hill = get_vec<3>(t, "formation.position_error_hill", path);
  s.velocity_error_hill = get_vec<3>(t, "formation.velocity_error_hill", path);
  s.u0 = get_vec<4>(t, "attitude.u", path);
  s.ud0 = get_vec<4>(t, "attitude.ud", path);
  s.alpha = get(t, "control.alpha", path);
  s.beta = get(t, "control.beta", path);
  s.disturbance_fd = get(t, "pd.disturbance_fd", path);
  s.kd = get(t, "pd.kd", path);
  s.kp = get(t, "pd.kp", path);
  s.duration_periods = get(t, "run.duration_periods", path);
  s.rel_tol = get(t, "run.rel_tol", path);
  s.abs_tol = get(t, "run.abs_tol", path);
  if (!(s.leader_radius > 0.0 && s.mass > 0.0 && s.inertia.minCoeff() > 0.0 && s.rho0 > 0.0 &&
        s.duration_periods > 0.0)) {
    throw std::runtime_error(path + ": radius, mass, inertia, rho0 and duration must be > 0");
  }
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
