#include "gnc/reconfiguration/relative_orbit.hpp"

#include <cmath>

#include "gnc/common/finite.hpp"

namespace fsw::gnc::reconfiguration {

Status relative_orbit_from_state(const Vec4& p, double omega, RelativeOrbit& out) {
  if (!all_finite(p) || !all_finite(omega) || !(omega > 0.0)) {
    return Status::kInvalidInput;
  }
  const double c = 3.0 * p(0) + 2.0 * p(3) / omega;  // a cos(phi)
  const double s = p(2) / omega;                     // a sin(phi)
  out.a = std::hypot(c, s);                          // Eq. (11)
  out.b = 2.0 * omega * p(0) + p(3);                 // Eq. (12)
  out.d = p(1) - 2.0 * p(2) / omega;                 // Eq. (13)
  out.phi = std::atan2(s, c);                        // Eq. (14), quadrant-correct
  return Status::kOk;
}

Vec4 relative_orbit_state(const RelativeOrbit& o, double omega, double t) {
  const double arg = omega * t + o.phi;
  const double c = std::cos(arg);
  const double s = std::sin(arg);
  return Vec4(-o.a * c + 2.0 * o.b / omega,        // Eq. (7)
              2.0 * o.a * s - 3.0 * o.b * t + o.d,  // Eq. (8)
              omega * o.a * s,                      // Eq. (9)
              2.0 * omega * o.a * c - 3.0 * o.b);   // Eq. (10)
}

}  // namespace fsw::gnc::reconfiguration
