// Inertial attitude angle and its maximum bound (Yoshimura 2018, Eqs. 36, 79).
//
// Eq. (36): Psi(t) = theta(t) + psi(t) + psi_offset with theta = Omega t (theta(0) = 0).
// Eq. (79): with T0 = 0 (and T1 = 0), psi_d = atan2(2 cos p, sin p), p = Omega(t - t0) - Theta,
// so Psi_dot = Omega (1 - 2 / (sin^2 p + 4 cos^2 p)) = 0 <=> cos(2p) = -1/3, i.e.
// t - t0 = (2 Theta +- arccos(-1/3)) / (2 Omega) + k pi / Omega. This is Eq. (79) as printed
// (the text cites it as "Eq. (3.5)"). The estimate is |Psi| (exact T0) at those instants; the
// exact bound refines each instant by Newton's method on Psi_dot = 0 and adds the end points.
#pragma once

#include <array>
#include <cstddef>

#include "gnc/common/status.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace fsw::gnc::reconfiguration {

// Eq. (36), wrapped to (-pi, pi].
double inertial_attitude(double omega, double t, double psi, double psi_offset);

struct InertialReference {
  double Psi = 0.0;
  double Psi_dot = 0.0;
  double Psi_ddot = 0.0;
};
// Psi of the reference direction psi = psi_d(t) (perfect tracking).
Status reference_inertial_attitude(const MinEnergyPlan& plan, double psi_offset, double t,
                                   InertialReference& out);

inline constexpr std::size_t kMaxBoundCandidates = 64;
inline constexpr int kNewtonIterations = 30;

struct AttitudeBound {
  double estimated = 0.0;      // rad, max |Psi| at the Eq. (79) instants
  double exact = 0.0;          // rad, max |Psi| over [t0, tf] (Newton-refined)
  double t_estimated = 0.0;    // s, instant of the estimated bound
  double t_exact = 0.0;        // s, instant of the exact bound
  std::size_t candidates = 0;  // number of Eq. (79) instants inside [t0, tf]
};

Status attitude_bound(const MinEnergyPlan& plan, double psi_offset, AttitudeBound& out);

}  // namespace fsw::gnc::reconfiguration
