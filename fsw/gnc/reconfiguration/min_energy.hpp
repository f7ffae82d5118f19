// Fixed-time minimum-energy reconfiguration input (Yoshimura 2018, Eqs. 41, 56-57; method of
// Palmer 2006 replaced here by the equivalent closed-form controllability Gramian).
//
// Minimising J = int_{t0}^{tf} (u_x^2 + u_y^2) dt (Eq. 41) subject to the linear HCW dynamics
// and fixed end states gives, in modal coordinates (Eq. 28: xi_dot = Am xi + Bm u),
//   u(t) = Bm^T PhiM(tf - t)^T nu,   nu = W^-1 (xi_f - PhiM(tf - t0) xi_0),
//   W = int_0^{dt} PhiM(s) Bm Bm^T PhiM(s)^T ds,   J_min = dxi^T W^-1 dxi.
// With beta = Omega (tf - t0), Omega W(beta) is (derived symbolically, see docs/reconfiguration.md)
//   W11 = 5b/2 + 3 sin(2b)/4     W12 = -3 sin^2(b)/2        W13 = 8 - 8 cos b - 6 b sin b
//   W14 = -2 sin b               W22 = 5b/2 - 3 sin(2b)/4   W23 = 8 sin b - 6 b cos b
//   W24 = 2 - 2 cos b            W33 = b (3 b^2 + 4)        W34 = 3 b^2 / 2      W44 = b.
// Writing u out with PhiM of Eq. (29) gives exactly the form of Eqs. (56)-(57):
//   u_x = 2/3 T1 + Lambda/2 sin(Omega (t - t0) - Theta)
//   u_y = T0 - T1 Omega (t - t0) + Lambda cos(Omega (t - t0) - Theta)
// with T1 = 3 nu3, T0 = nu4 + beta T1, Lambda = 2 hypot(nu1, nu2) >= 0 and
// Theta = beta + atan2(nu2, nu1) + pi. (The costate equations give the same form: the
// oscillatory costate pair rotates at Omega, lambda3 is constant and lambda4 is linear in t.)
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/hcw.hpp"

namespace fsw::gnc::reconfiguration {

struct MinEnergyPlan {
  double omega = 0.0;
  double t0 = 0.0;       // s, manoeuvre start
  double tf = 0.0;       // s, manoeuvre end
  double beta = 0.0;     // rad, Omega (tf - t0)
  Vec4 nu = Vec4::Zero();  // W^-1 dxi (modal), m/s^2 units after scaling
  double T0 = 0.0;       // m/s^2   (Eq. 57)
  double T1 = 0.0;       // m/s^2   (Eqs. 56-57)
  double Lambda = 0.0;   // m/s^2   (Eqs. 56-57), >= 0
  double Theta = 0.0;    // rad     (Eqs. 56-57), wrapped to (-pi, pi]
  double cost = 0.0;     // m^2/s^3, J of Eq. (41) = dxi^T W^-1 dxi
};

// Eq. (41) Gramian in modal coordinates (see header comment); returns Omega * W.
Mat4 scaled_modal_gramian(double beta);

// Plans the minimum-energy input from the scaled state x0 at t0 to the scaled state xf at tf.
// Fails with kInvalidInput for non-finite data, omega <= 0 or tf <= t0, and with
// kSingularMatrix when the Gramian cannot be factorised (beta too small).
Status plan_min_energy(double omega, double t0, const Vec4& x0_scaled, double tf,
                       const Vec4& xf_scaled, MinEnergyPlan& out);

// Input of Eqs. (56)-(57) and its first two time derivatives (needed by the tracker, Eq. 39).
struct InputSample {
  Vec2 u = Vec2::Zero();
  Vec2 u_dot = Vec2::Zero();
  Vec2 u_ddot = Vec2::Zero();
};
Status evaluate_input(const MinEnergyPlan& plan, double t, InputSample& out);

// Input straight from the Gramian expression u = Bm^T PhiM(tf - t)^T nu (no use of the
// constants); lets tests check that Eqs. (56)-(57) reproduce it.
Vec2 gramian_input(const MinEnergyPlan& plan, double t);

// Closed-form integral of |u|^2 of the Eqs. (56)-(57) form over [ta, tb] (any window, also
// outside [t0, tf] where the formula is merely extrapolated). Over [t0, tf] it equals plan.cost.
double input_energy(const MinEnergyPlan& plan, double ta, double tb);

}  // namespace fsw::gnc::reconfiguration
