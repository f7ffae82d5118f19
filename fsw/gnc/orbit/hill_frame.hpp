// The Hill (LVLH) frame of the leader (Cho & Udwadia 2013, Eq. 16): x radial, z along the
// orbital angular momentum, y completing the triad. R maps ECI to Hill:
//   [x + r_L; y; z] = R X.
// R, dR/dt and d2R/dt2 are computed exactly from the leader's position, velocity,
// acceleration and jerk (no finite differences), together with r_L and its two derivatives.
#pragma once

#include "gnc/common/types.hpp"
#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::gnc {

struct LeaderKinematics {  // leader position and its first three time derivatives, ECI
  Vec3 r = Vec3::Zero();
  Vec3 v = Vec3::Zero();
  Vec3 a = Vec3::Zero();
  Vec3 j = Vec3::Zero();
};

struct HillFrame {
  Mat3 R = Mat3::Identity();  // rows R1, R2, R3 (Eq. 16)
  Mat3 Rd = Mat3::Zero();
  Mat3 Rdd = Mat3::Zero();
  double rL = 0.0;    // |r_L|
  double rLd = 0.0;   // d|r_L|/dt
  double rLdd = 0.0;  // d2|r_L|/dt2
};

// Leader kinematics under two-body + J2: a = g(r), j = (dg/dr) v.
LeaderKinematics leader_kinematics_j2(const Vec3& r, const Vec3& v,
                                      const GravityModel& model = GravityModel{});

// Requires |r| > 0 and r not parallel to v (validated by the caller).
HillFrame hill_frame(const LeaderKinematics& leader);

// Hill-frame relative state (x, x') to ECI (X, X') and back, via Eq. (16) and its derivative:
// X = R^T (x + r_L e1),  X' = R^T (x' + r_L' e1) + R'^T (x + r_L e1).
void hill_to_eci(const HillFrame& hill, const Vec3& x, const Vec3& xd, Vec3* X, Vec3* Xd);
void eci_to_hill(const HillFrame& hill, const Vec3& X, const Vec3& Xd, Vec3* x, Vec3* xd);

}  // namespace fsw::gnc
