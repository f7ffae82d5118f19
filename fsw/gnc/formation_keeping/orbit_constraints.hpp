// Orbital constraints of a follower in the leader's Hill frame, written as A11 X'' = b1
// (Cho & Udwadia 2013, Eqs. 33-41) with Baumgarte stabilisation (Eq. 8).
//
// Derivation (Eqs. 36-41 as printed carry typos: Eqs. 37a, 38a, 39a and 41b have X' or X''
// where X or X' belongs, and b1 cannot contain the unknown X''). With rho = X - r_Lvec,
// the Hill coordinates are p_k = R_k X - r_L delta_k1 = R_k rho (because R r_Lvec = r_L e1), so
//   p_k'  = R_k' rho + R_k rho'
//   p_k'' = R_k X'' + c_k,   c_k := R_k'' rho + 2 R_k' rho' - R_k a_L
// where the last form uses d2/dt2 (R_k r_Lvec) = r_L'' delta_k1. c_k equals
// R_k'' X + 2 R_k' X' - r_L'' delta_k1 exactly, but is free of the cancellation of 7e6 m terms.
//   PCO (Eq. 34):  phi1 = p2^2 + p3^2 - rho0^2         (Eq. 36a)
//                  phi1' = 2 p2 p2' + 2 p3 p3'          (Eq. 37a corrected)
//                  phi1'' = 2 p2'^2 + 2 p2 p2'' + 2 p3'^2 + 2 p3 p3''   (Eq. 38a corrected)
//     => A11 row = 2 (p2 R2 + p3 R3)                    (Eq. 41a corrected: p_k, not R_k X')
//        b1      = -2 p2'^2 - 2 p2 c2 - 2 p3'^2 - 2 p3 c3 - alpha1 phi1' - beta1 phi1
//                  phi2 = 2 p1 - p3                      (Eq. 36b)
//     => A11 row = 2 R1 - R3,  b1 = -(2 c1 - c3) - alpha2 phi2' - beta2 phi2   (Eq. 39b)
//   Three-axis (Section IV, case 1): y = rho0 cos(w0 t + f0), z = rho0 sin(w0 t + f0), 2x = z.
//
// A changing radius (a commanded rho0 slew; the paper keeps rho0 constant). With rho0(t) the
// constraints become time-dependent, which Udwadia-Kalaba handles through b1 alone (A11 is
// unchanged). With r = rho0, r' and r'' given:
//   PCO:        phi1' = 2 p2 p2' + 2 p3 p3' - 2 r r'
//               b1   += 2 (r'^2 + r r'')                         (from -(rho0^2)'')
//   Three-axis: phi = p2 - r cos, phi' = p2' + r w0 sin - r' cos,
//               b1 = -c2 + (r cos)'' - ...,  (r cos)'' = r'' cos - 2 r' w0 sin - r w0^2 cos
//               (and likewise with sin for z: (r sin)'' = r'' sin + 2 r' w0 cos - r w0^2 sin).
// With r' = r'' = 0 each expression is the constant-radius one above, bit for bit.
#pragma once

#include "gnc/common/types.hpp"
#include "gnc/formation_keeping/baumgarte_gains.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::gnc::fk {

template <int S>
struct OrbitConstraintRows {
  Mat<S, 3> A11 = Mat<S, 3>::Zero();
  Vec<S> b1 = Vec<S>::Zero();
  Vec<S> phi = Vec<S>::Zero();
  Vec<S> phi_dot = Vec<S>::Zero();
};

// Hill coordinates of the follower relative to the leader and their rates, plus c_k above.
// rho0 and its time derivatives (zero rates: the paper's constant radius).
struct RadiusProfile {
  double rho0 = 0.0;
  double rate = 0.0;   // m/s
  double accel = 0.0;  // m/s^2
};

struct HillRelative {
  Vec3 p = Vec3::Zero();
  Vec3 pd = Vec3::Zero();
  Vec3 c = Vec3::Zero();
};

HillRelative hill_relative(const HillFrame& hill, const LeaderKinematics& leader, const Vec3& X,
                           const Vec3& Xd);

// Eqs. (34)-(41), s = 2.
OrbitConstraintRows<2> pco_constraints(const HillFrame& hill, const HillRelative& rel,
                                       const RadiusProfile& radius, const OrbitGains& gains);

// Three independent orbital constraints (s = 3), Section IV case 1.
OrbitConstraintRows<3> three_axis_constraints(const HillFrame& hill, const HillRelative& rel,
                                              double t, const RadiusProfile& radius, double omega0,
                                              double phase0, const OrbitGains& gains);

}  // namespace fsw::gnc::fk
