// Target-pointing and unit-norm attitude constraints as A21 X'' + A22 u'' = b2
// (Cho & Udwadia 2013, Eqs. 43-52).
//
// xi = X_t - X is the line of sight (ECI); the body z axis must be parallel to T(u) xi:
//   phi3 = -T2 xi,  phi4 = T1 xi  (Eqs. 45c-d, 46),  phi5 = |u|^2 - 1  (Eqs. 47-48).
// T is quadratic in u (T = B(u,u), quat_T_bilinear), so T' = 2B(u,u') and
// T'' = 2B(u',u') + 2B(u,u''). With xi'' = X_t'' - X'', differentiating phi3 = -T2 xi twice:
//   phi3'' = -2 B2(u',u') xi - [d(T2 xi)/du] u'' - 2 T2' xi' - T2 X_t'' + T2 X''
// so phi3'' = -alpha3 phi3' - beta3 phi3 reads A21 X'' + A22 u'' = b2 with
//   A21 row 1 = T2,  A22 row 1 = -d(T2 xi)/du                                     (Eqs. 50-51)
//   b2 row 1  = 2 B2(u',u') xi + 2 T2' xi' + T2 X_t'' - alpha3 phi3' - beta3 phi3    (Eq. 52)
// and the same with the sign flipped and T1 for phi4. Eqs. (50)-(52) as printed agree with
// this derivation (checked term by term, and numerically in tests/unit/test_constraints.cpp).
#pragma once

#include "gnc/common/types.hpp"
#include "gnc/formation_keeping/baumgarte_gains.hpp"

namespace fsw::gnc::fk {

struct AttitudeConstraintRows {
  Mat3 A21 = Mat3::Zero();   // Eq. (50)
  Mat34 A22 = Mat34::Zero();  // Eq. (51)
  Vec3 b2 = Vec3::Zero();    // Eq. (52)
  Vec3 phi = Vec3::Zero();   // phi3, phi4, phi5
  Vec3 phi_dot = Vec3::Zero();
  Vec3 los_body = Vec3::Zero();  // T xi, the line of sight in body axes (Fig. A1)
};

struct PointingTarget {
  Vec3 pos = Vec3::Zero();
  Vec3 vel = Vec3::Zero();
  Vec3 acc = Vec3::Zero();
};

AttitudeConstraintRows attitude_constraints(const Vec3& X, const Vec3& Xd, const Vec4& u,
                                            const Vec4& ud, const PointingTarget& target,
                                            const AttitudeGains& gains);

// theta = angle between body z and T xi, rad (Section V, Fig. A1).
double pointing_angle(const Vec3& los_body);

}  // namespace fsw::gnc::fk
