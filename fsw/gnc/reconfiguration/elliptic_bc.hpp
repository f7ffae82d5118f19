// Elliptic-input boundary conditions, start time and end time (Yoshimura 2018, Eqs. 61-78).
//
// Derivation notes (checked in tests/reconfiguration/test_elliptic_bc.cpp):
// * With xi3, xi4 unchanged (K2 = K5 = 0), T1 = 0 (elliptic input, Eqs. 56-57) is the single
//   linear condition of Eq. (61) on dxi = xi_f - xi_hf. With xi1 = Omega a cos(gamma),
//   xi2 = Omega a sin(gamma) (Eqs. 62-63; the paper's "a" there is Omega times the orbit size
//   of Eq. 11) Eq. (67) is equivalent to a_f sin(gamma_f + beta/2) = a_0 sin(gamma_0 - beta/2).
//   Eqs. (68)-(69) make both sides zero: they are sufficient, not equivalent, and they fix
//   gamma_0 and gamma_f only modulo pi (Eqs. 70-71 pick one branch each).
// * Branch used here: gamma_f = gamma_0 - beta, i.e. the final modal point lies on the ray of
//   the free (coasting) final point, so dxi is purely radial. With gamma_0 = beta/2 (mod pi)
//   this satisfies Eqs. (70)-(71) modulo pi. The paper's case 1 has gamma_0 = beta/2 + pi, so
//   its final point is gamma_f = -beta/2 + pi. This branch reproduces Table 1's attitude
//   bounds (34.4/35.2, 48.0/50.8, 32.2/32.4 deg); the other branch (gamma_f = -beta/2 taken
//   literally) needs 9x the energy (J = 1.21e-4 instead of 1.35e-5 m^2/s^3 for case 1).
// * Eq. (76) is printed with arctan, i.e. it holds modulo pi: t0 = 2 gamma_i/Omega - tf + 2k pi/Omega.
// * Eq. (77) (equivalently Eq. 75: Psi(t0) = 0) has two roots per orbital period of tf; the
//   "tf + 2N pi/Omega" family of the text solves it only approximately (e.g. case 1: roots
//   18385.8 s and 28265.0 s, not 18385.8 + 9952.8 s).
#pragma once

#include <array>
#include <cstddef>

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace fsw::gnc::reconfiguration {

// Reconfiguration problem: initial scaled state at t = 0 (where theta = 0, Eq. 75 text),
// target orbit size and the attitude offset of Eq. (36).
struct ReconfigurationProblem {
  double omega = 0.0;        // rad/s
  Vec4 x_initial = Vec4::Zero();  // scaled state at t = 0 (Eq. 3)
  double a_final = 0.0;      // m, target relative-orbit size (Eq. 11)
  double psi_offset = 0.0;   // rad, Eq. (36)
};

// The paper's starting point (Sec. 4): the follower at (x, y) at t = 0 on a leader-centred
// relative ellipse, i.e. with the velocity of Eqs. (12)-(13) for b = d = 0:
// xdot = Omega y / 2, ydot = -2 Omega x. Physical state [x, y, xdot, ydot].
Vec4 centred_ellipse_state(double omega, double x, double y);
// The problem that starts there (scaled state at t = 0, Eq. 3).
ReconfigurationProblem centred_ellipse_problem(double omega, double x, double y, double a_final,
                                               double psi_offset);

// Modal polar angle gamma of Eqs. (62)-(63): atan2(xi2, xi1).
double modal_angle(const Vec4& x_scaled);

// Final scaled state on the orbit of size a_final (Eqs. 61-73, branch described above), with
// xi3, xi4 equal to their homogeneous values at tf (drift and centre kept: K2 = K5 = 0).
Status elliptic_final_state(double omega, double t0, const Vec4& x0_scaled, double tf,
                            double a_final, Vec4& xf_scaled);

// Eq. (76) (modulo pi, see above): smallest t0 in [0, 2 pi/Omega) for the given tf.
// kNoSolution if that t0 is not before tf.
Status start_time_eq76(double omega, double gamma_initial, double tf, double& t0);

// Full plan for (t0, tf): coast from t = 0 to t0 (Eq. 5), elliptic target, minimum-energy input.
Status plan_for_times(const ReconfigurationProblem& pr, double t0, double tf, MinEnergyPlan& plan);

// Eq. (77) residual: wrap(psi_d0 + Omega t0 + psi_offset), with t0 from Eq. (76) and psi_d0
// the angle of the planned input at t0 (Eq. 74, quadrant-correct atan2). Zero <=> Eq. (75).
Status eq77_residual(const ReconfigurationProblem& pr, double tf, double& residual, double& t0);

inline constexpr std::size_t kMaxEndTimeRoots = 16;
inline constexpr int kEndTimeScanSamples = 2048;
inline constexpr int kBisectionIterations = 80;

struct EndTimeSolution {
  std::array<double, kMaxEndTimeRoots> tf{};
  std::array<double, kMaxEndTimeRoots> t0{};
  std::size_t count = 0;
  // Eq. (78) fallback, used when no root exists in the window: tf minimising |residual|,
  // and Gamma = the remaining initial attitude error.
  bool relaxed = false;
  double relaxed_tf = 0.0;
  double relaxed_t0 = 0.0;
  double gamma = 0.0;
};

// Finds every root of Eq. (77) with tf in [tf_lo, tf_hi] (bounded scan + bisection). With no
// root, fills the Eq. (78) fallback (relaxed = true). kInvalidInput for a bad window.
Status solve_end_time(const ReconfigurationProblem& pr, double tf_lo, double tf_hi,
                      EndTimeSolution& out);

}  // namespace fsw::gnc::reconfiguration
