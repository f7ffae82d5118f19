// Relative-orbit parameters of the free HCW motion (Yoshimura 2018, Eqs. 7-14).
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"

namespace fsw::gnc::reconfiguration {

struct RelativeOrbit {
  double a = 0.0;    // m, size (Eq. 11)
  double b = 0.0;    // m/s, drift velocity (Eq. 12)
  double d = 0.0;    // m, along-track centre (Eq. 13)
  double phi = 0.0;  // rad, phase (Eq. 14)
};

// Eqs. (11)-(14) from the physical state p = [x, y, xdot, ydot] taken as the initial state.
// Eq. (14) is printed with arctan; the quadrant-correct phase that makes Eqs. (7)-(10)
// reproduce the state is atan2(xdot/Omega, 3x + 2 ydot/Omega) (since 3x + 2ydot/Omega =
// a cos(phi) and xdot/Omega = a sin(phi) at t = 0).
Status relative_orbit_from_state(const Vec4& physical, double omega, RelativeOrbit& out);

// Eqs. (7)-(10): physical state at time t after the reference state of `orbit`.
Vec4 relative_orbit_state(const RelativeOrbit& orbit, double omega, double t);

}  // namespace fsw::gnc::reconfiguration
