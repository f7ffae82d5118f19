#include "gnc/formation_keeping/orbit_constraints.hpp"

#include <cmath>

namespace fsw::gnc::fk {

HillRelative hill_relative(const HillFrame& hill, const LeaderKinematics& leader, const Vec3& X,
                           const Vec3& Xd) {
  const Vec3 rho = X - leader.r;
  const Vec3 rhod = Xd - leader.v;
  HillRelative rel;
  rel.p = hill.R * rho;
  rel.pd = hill.Rd * rho + hill.R * rhod;
  rel.c = hill.Rdd * rho + 2.0 * hill.Rd * rhod - hill.R * leader.a;
  return rel;
}

OrbitConstraintRows<2> pco_constraints(const HillFrame& hill, const HillRelative& rel,
                                       const RadiusProfile& radius, const OrbitGains& gains) {
  const auto& [rho0, r1, r2] = radius;  // rho0 and its first two time derivatives
  const auto& [p, pd, c] = rel;         // Hill position, rate and p'' - R X'' (see header)
  OrbitConstraintRows<2> o;
  // phi1: y^2 + z^2 = rho0^2 (Eqs. 34a, 36a, 37a, 41 corrected; see header)
  o.phi(0) = p(1) * p(1) + p(2) * p(2) - rho0 * rho0;
  o.phi_dot(0) = 2.0 * (p(1) * pd(1) + p(2) * pd(2)) - 2.0 * rho0 * r1;
  o.A11.row(0) = 2.0 * (p(1) * hill.R.row(1) + p(2) * hill.R.row(2));
  o.b1(0) = -2.0 * pd(1) * pd(1) - 2.0 * p(1) * c(1) - 2.0 * pd(2) * pd(2) - 2.0 * p(2) * c(2) +
            2.0 * (r1 * r1 + rho0 * r2) - gains.alpha[0] * o.phi_dot(0) - gains.beta[0] * o.phi(0);
  // phi2: 2x = z (Eqs. 34b, 36b, 37b, 39b)
  o.phi(1) = 2.0 * p(0) - p(2);
  o.phi_dot(1) = 2.0 * pd(0) - pd(2);
  o.A11.row(1) = 2.0 * hill.R.row(0) - hill.R.row(2);
  o.b1(1) = -(2.0 * c(0) - c(2)) - gains.alpha[1] * o.phi_dot(1) - gains.beta[1] * o.phi(1);
  return o;
}

OrbitConstraintRows<3> three_axis_constraints(const HillFrame& hill, const HillRelative& rel,
                                              double t, const RadiusProfile& radius, double omega0,
                                              double phase0, const OrbitGains& gains) {
  const auto& [rho0, r1, r2] = radius;  // rho0 and its first two time derivatives
  const auto& [p, pd, c] = rel;         // Hill position, rate and p'' - R X'' (see header)
  const double ang = omega0 * t + phase0;
  const double cy = std::cos(ang);
  const double sy = std::sin(ang);
  const double w2 = omega0 * omega0;
  OrbitConstraintRows<3> o;
  // y = rho0 cos(w0 t + f0):  R2 X'' = -c2 - rho0 w0^2 cos - alpha phi' - beta phi
  o.phi(0) = p(1) - rho0 * cy;
  o.phi_dot(0) = pd(1) + rho0 * omega0 * sy - r1 * cy;
  o.A11.row(0) = hill.R.row(1);
  o.b1(0) = -c(1) - rho0 * w2 * cy + (r2 * cy - 2.0 * r1 * omega0 * sy) - gains.alpha[0] * o.phi_dot(0) -
            gains.beta[0] * o.phi(0);
  // z = rho0 sin(w0 t + f0):  R3 X'' = -c3 - rho0 w0^2 sin - alpha phi' - beta phi
  o.phi(1) = p(2) - rho0 * sy;
  o.phi_dot(1) = pd(2) - rho0 * omega0 * cy - r1 * sy;
  o.A11.row(1) = hill.R.row(2);
  o.b1(1) = -c(2) - rho0 * w2 * sy + (r2 * sy + 2.0 * r1 * omega0 * cy) - gains.alpha[1] * o.phi_dot(1) -
            gains.beta[1] * o.phi(1);
  // 2x = z, as Eq. (39b)
  o.phi(2) = 2.0 * p(0) - p(2);
  o.phi_dot(2) = 2.0 * pd(0) - pd(2);
  o.A11.row(2) = 2.0 * hill.R.row(0) - hill.R.row(2);
  o.b1(2) = -(2.0 * c(0) - c(2)) - gains.alpha[2] * o.phi_dot(2) - gains.beta[2] * o.phi(2);
  return o;
}

}  // namespace fsw::gnc::fk
