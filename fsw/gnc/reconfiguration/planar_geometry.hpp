// Geometry of a measurement shared by the RECONFIG law and the re-planner: the leader's orbit
// plane (Hill axes, x radial, z orbit normal, and its rate |h|/r^2) and the body's in-plane
// angle psi (Yoshimura 2018: angle of x_b in the leader frame, Sec. 3).
#pragma once

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"

namespace fsw::gnc::reconfiguration {

struct PlanarGeometry {
  Vec3 xh = Vec3::Zero();     // radial
  Vec3 yh = Vec3::Zero();     // along-track
  Vec3 zh = Vec3::Zero();     // orbit normal
  double omega_leader = 0.0;  // rad/s, |h| / r^2
  Vec3 bx = Vec3::Zero();     // body x axis (the two thrusters' direction), ECI
  double psi = 0.0;           // rad, body x axis in the leader frame
  bool planar = false;        // body z within 1 deg of the orbit normal
};

// kInvalidInput if the leader state is degenerate (r = 0 or r parallel to v).
inline Status planar_geometry(const Vec3& rL, const Vec3& vL, const Vec4& u, PlanarGeometry* g) {
  const Vec3 hL = rL.cross(vL);
  const double rn = rL.norm();
  const double hn = hL.norm();
  if (!(rn > 0.0) || !(hn > 0.0)) {
    return Status::kInvalidInput;
  }
  g->xh = rL / rn;
  g->zh = hL / hn;
  g->yh = g->zh.cross(g->xh);
  g->omega_leader = hn / (rn * rn);
  const Mat3 T = quat_T(u) / u.squaredNorm();  // ECI -> body
  g->bx = T.row(0).transpose();                 // body axes in ECI
  const Vec3 bz = T.row(2).transpose();
  constexpr double kCosPlanarTolerance = 0.99984769515639127;  // cos(1 deg)
  g->planar = bz.dot(g->zh) >= kCosPlanarTolerance;
  g->psi = std::atan2(g->bx.dot(g->yh), g->bx.dot(g->xh));
  return Status::kOk;
}

// The geometry the two-thruster law can fly: planar attitude and a leader rate within 1 % of
// the planned Omega.
inline bool flyable_geometry(const Vec3& rL, const Vec3& vL, const Vec4& u, double omega, PlanarGeometry* g) {
  return planar_geometry(rL, vL, u, g) == Status::kOk && g->planar &&
         !(std::fabs(g->omega_leader - omega) > 0.01 * omega);
}

}  // namespace fsw::gnc::reconfiguration
