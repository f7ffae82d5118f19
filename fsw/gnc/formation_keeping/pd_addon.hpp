// PD add-on for small unmodelled dynamics (Cho & Udwadia 2013, Eq. 89):
//   M q'' = Q + Q^C + (Q~ + K_D e' + K_P e),   e = q_ref - q,
// with q_ref the undisturbed trajectory of Eq. (70). The gains carry units of kg/s and kg/s^2
// (Section V), i.e. they act on the translational coordinates; the attitude is left to the
// closed-form law, which already tracks the (slightly moved) line of sight.
#pragma once

#include "gnc/common/types.hpp"

namespace fsw::gnc::fk {

struct PdGains {
  double kd = 0.0;  // kg/s
  double kp = 0.0;  // kg/s^2
};

// Eq. (89), translational part: K_D (X_ref' - X') + K_P (X_ref - X), N (ECI).
inline Vec3 pd_addon_force(const PdGains& g, const Vec3& X_ref, const Vec3& Xd_ref, const Vec3& X,
                           const Vec3& Xd) {
  return g.kd * (Xd_ref - Xd) + g.kp * (X_ref - X);
}

}  // namespace fsw::gnc::fk
