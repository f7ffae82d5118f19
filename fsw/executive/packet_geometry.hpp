// Geometry of a sensor packet shared by the RECONFIG cycle and the re-planner: the leader's
// orbit plane (Hill axes, x radial, z orbit normal, and its rate |h|/r^2) and the body's
// in-plane angle psi (Yoshimura 2018: angle of x_b in the leader frame, Sec. 3).
#pragma once

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/types.hpp"

extern "C" {
#include "formation_sensor_t.h"
}

namespace fsw::executive {

template <int N>
gnc::Vec<N> to_vec(const double (&a)[N]) {
  gnc::Vec<N> v;
  for (int i = 0; i < N; ++i) {
    v(i) = a[i];
  }
  return v;
}

struct PlanarGeometry {
  gnc::Vec3 xh = gnc::Vec3::Zero();  // radial
  gnc::Vec3 yh = gnc::Vec3::Zero();  // along-track
  gnc::Vec3 zh = gnc::Vec3::Zero();  // orbit normal
  double omega_leader = 0.0;         // rad/s, |h| / r^2
  gnc::Vec3 bx = gnc::Vec3::Zero();  // body x axis (the two thrusters' direction), ECI
  double psi = 0.0;                  // rad, body x axis in the leader frame
  bool planar = false;               // body z within 1 deg of the orbit normal
};

// false if the leader state is degenerate (r = 0 or r parallel to v).
inline bool planar_geometry(const formation_sensor_t& m, PlanarGeometry* g) {
  const gnc::Vec3 rL = to_vec(m.leader_r);
  const gnc::Vec3 vL = to_vec(m.leader_v);
  const gnc::Vec3 hL = rL.cross(vL);
  const double rn = rL.norm();
  const double hn = hL.norm();
  if (!(rn > 0.0) || !(hn > 0.0)) {
    return false;
  }
  g->xh = rL / rn;
  g->zh = hL / hn;
  g->yh = g->zh.cross(g->xh);
  g->omega_leader = hn / (rn * rn);
  const gnc::Vec4 u = to_vec(m.u);
  const gnc::Mat3 T = gnc::quat_T(u) / u.squaredNorm();  // ECI -> body
  g->bx = T.row(0).transpose();                           // body axes in ECI
  const gnc::Vec3 bz = T.row(2).transpose();
  constexpr double kCosPlanarTolerance = 0.99984769515639127;  // cos(1 deg)
  g->planar = bz.dot(g->zh) >= kCosPlanarTolerance;
  g->psi = std::atan2(g->bx.dot(g->yh), g->bx.dot(g->xh));
  return true;
}

}  // namespace fsw::executive
