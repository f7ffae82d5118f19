// Fixed-time minimum-energy input (Yoshimura 2018, Eqs. 41, 47-60, 56-57).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/min_energy.hpp"
#include "gnc/reconfiguration/modal.hpp"

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Mat4;
using fsw::gnc::Status;
using fsw::gnc::Vec2;
using fsw::gnc::Vec4;

namespace {
constexpr double kW = 6.313e-4;

// A generic (non-elliptic) transfer: drift, centre and size all change.
struct Transfer {
  double t0 = 1500.0;
  double tf = 9800.0;
  Vec4 x0 = rc::to_scaled(Vec4(347.3, -3939.2, -1.2434, -0.4385), kW);
  Vec4 xf = rc::to_scaled(Vec4(-150.0, 900.0, 0.1, 0.25), kW);
};

rc::MinEnergyPlan make_plan(const Transfer& tr) {
  rc::MinEnergyPlan p;
  EXPECT_EQ(rc::plan_min_energy(kW, tr.t0, tr.x0, tr.tf, tr.xf, p), Status::kOk);
  return p;
}

Vec2 u_at(const rc::MinEnergyPlan& p, double t) {
  rc::InputSample s;
  EXPECT_EQ(rc::evaluate_input(p, t, s), Status::kOk);
  return s.u;
}

// Independent: RK4 of Eq. (3) (physical form) driven by the planned input.
Vec4 propagate(const rc::MinEnergyPlan& p, const Vec4& x0_scaled, int n) {
  Vec4 x = rc::to_physical(x0_scaled, kW);
  const double h = (p.tf - p.t0) / n;
  for (int i = 0; i < n; ++i) {
    const double t = p.t0 + h * i;
    const Vec4 k1 = rc::hcw_derivative(x, u_at(p, t), kW);
    const Vec4 k2 = rc::hcw_derivative(x + 0.5 * h * k1, u_at(p, t + 0.5 * h), kW);
    const Vec4 k3 = rc::hcw_derivative(x + 0.5 * h * k2, u_at(p, t + 0.5 * h), kW);
    const Vec4 k4 = rc::hcw_derivative(x + h * k3, u_at(p, t + h), kW);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return x;
}

double simpson_energy(const rc::MinEnergyPlan& p, double ta, double tb, int n) {
  const double h = (tb - ta) / n;  // n even
  double s = u_at(p, ta).squaredNorm() + u_at(p, tb).squaredNorm();
  for (int i = 1; i < n; ++i) {
    s += (i % 2 ? 4.0 : 2.0) * u_at(p, ta + h * i).squaredNorm();
  }
  return s * h / 3.0;
}
}  // namespace

TEST(MinEnergy, ClosedFormGramianMatchesQuadrature) {
  const double beta = 4.7;
  const double dt = beta / kW;
  const int n = 20000;
  const double h = dt / n;
  Mat4 q = Mat4::Zero();
  for (int i = 0; i <= n; ++i) {
    const double wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    const Mat4 ph = rc::modal_stm(kW, h * i);
    const rc::Mat42 pb = ph * rc::modal_input_matrix();
    q += wgt * pb * pb.transpose();
  }
  q *= h / 3.0;
  const Mat4 w = rc::scaled_modal_gramian(beta) / kW;
  // Simpson error ~ dt h^4 max|f''''| ~ 1e-13 relative here.
  EXPECT_LT((q - w).cwiseAbs().maxCoeff() / w.cwiseAbs().maxCoeff(), 1e-10);
}

TEST(MinEnergy, InputReachesTheFinalState) {
  const Transfer tr;
  const auto p = make_plan(tr);
  const Vec4 xf = propagate(p, tr.x0, 40000);
  const Vec4 want = rc::to_physical(tr.xf, kW);
  // RK4 with h = 0.2 s: truncation far below 1e-6 m; roundoff ~1e-9 m.
  EXPECT_LT((xf - want).head<2>().norm(), 1e-6);
  EXPECT_LT((xf - want).tail<2>().norm(), 1e-9);
}

TEST(MinEnergy, InputHasExactlyTheFormOfEqs56And57) {
  const Transfer tr;
  const auto p = make_plan(tr);
  // 1) The constants reproduce the Gramian expression u = Bm^T PhiM(tf - t)^T nu.
  double umax = 0.0;
  double err = 0.0;
  for (int i = 0; i <= 200; ++i) {
    const double t = tr.t0 + (tr.tf - tr.t0) * i / 200.0;
    umax = std::max(umax, u_at(p, t).norm());
    err = std::max(err, (u_at(p, t) - rc::gramian_input(p, t)).norm());
  }
  EXPECT_LT(err, 1e-14 * umax);
  // 2) Least-squares fit of sampled u onto the Eq. (56)-(57) basis: u_x on {1, sin, cos},
  //    u_y on {1, tau, sin, cos}. Residual at machine precision, and the fitted
  //    coefficients obey the structure of Eqs. (56)-(57): u_x const = -(2/3) slope_y / Omega,
  //    amplitude(u_y) = 2 amplitude(u_x), same phase.
  const int m = 400;
  Eigen::MatrixXd ax(m, 3), ay(m, 4);
  Eigen::VectorXd bx(m), by(m);
  for (int i = 0; i < m; ++i) {
    const double t = tr.t0 + (tr.tf - tr.t0) * i / (m - 1.0);
    const Vec2 u = rc::gramian_input(p, t);
    const double tau = t - tr.t0;
    const double s = std::sin(kW * tau);
    const double c = std::cos(kW * tau);
    ax.row(i) << 1.0, s, c;
    ay.row(i) << 1.0, kW * tau, s, c;
    bx(i) = u(0);
    by(i) = u(1);
  }
  const Eigen::VectorXd cx = ax.colPivHouseholderQr().solve(bx);
  const Eigen::VectorXd cy = ay.colPivHouseholderQr().solve(by);
  EXPECT_LT((ax * cx - bx).cwiseAbs().maxCoeff(), 1e-15 * umax * 100);
  EXPECT_LT((ay * cy - by).cwiseAbs().maxCoeff(), 1e-15 * umax * 100);
  const double t1 = -cy(1);  // u_y = T0 - T1 Omega tau + ...
  EXPECT_NEAR(cx(0), 2.0 / 3.0 * t1, 1e-12 * umax);
  EXPECT_NEAR(cy(0), p.T0, 1e-12 * umax);
  EXPECT_NEAR(t1, p.T1, 1e-12 * umax);
  // u_x osc = L/2 sin(w tau - Th) = L/2 (cos Th sin - sin Th cos); u_y osc = L (cos Th cos + sin Th sin)
  EXPECT_NEAR(cy(3), 2.0 * cx(1), 1e-12 * umax);
  EXPECT_NEAR(cy(2), -2.0 * cx(2), 1e-12 * umax);
  EXPECT_NEAR(std::hypot(cy(2), cy(3)), p.Lambda, 1e-12 * umax);
}

TEST(MinEnergy, CostOfEq41ByThreeIndependentMethods) {
  const Transfer tr;
  const auto p = make_plan(tr);
  const double j_gram = p.cost;                                  // dxi^T W^-1 dxi
  const double j_form = rc::input_energy(p, tr.t0, tr.tf);       // integral of Eqs. 56-57
  const double j_quad = simpson_energy(p, tr.t0, tr.tf, 20000);  // quadrature of u(t)
  EXPECT_NEAR(j_form / j_gram, 1.0, 1e-12);
  EXPECT_NEAR(j_quad / j_gram, 1.0, 1e-12);
}

TEST(MinEnergy, NoOtherInputReachesTheTargetWithLessEnergy) {
  // Independent optimum: piecewise-constant input on N segments, minimum-norm solution of the
  // 4 terminal constraints (exact ZOH response from the modal STM integrated by Simpson).
  // Its energy converges to the closed form from above.
  const Transfer tr;
  const auto p = make_plan(tr);
  const int n = 300;
  const double h = (tr.tf - tr.t0) / n;
  Eigen::MatrixXd g(4, 2 * n);
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, 4, 2> acc = Eigen::Matrix<double, 4, 2>::Zero();
    const int sub = 40;
    for (int i = 0; i <= sub; ++i) {
      const double wgt = (i == 0 || i == sub) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const double t = tr.t0 + h * k + h * i / sub;
      acc += wgt * rc::modal_stm(kW, tr.tf - t) * rc::modal_input_matrix();
    }
    g.block<4, 2>(0, 2 * k) = acc * (h / sub / 3.0);
  }
  const Vec4 dxi = rc::to_modal(tr.xf) - rc::modal_stm(kW, tr.tf - tr.t0) * rc::to_modal(tr.x0);
  const Eigen::VectorXd useg = g.transpose() * (g * g.transpose()).ldlt().solve(dxi);
  const double j_disc = useg.squaredNorm() * h;
  EXPECT_GE(j_disc, p.cost * (1.0 - 1e-12));
  // Excess of the best piecewise-constant input ~ (Omega h)^2 / 12 = 2.6e-5 (Omega h = 0.0175).
  EXPECT_LT(j_disc / p.cost - 1.0, 1e-4);
}

// Palmer-form constants of the paper (Eqs. 47-60), to check the printed formulas against the
// Gramian solution.
namespace {
Mat4 bp_eq47(double beta) {
  Mat4 b;
  b << 2, -2, 0, 0, 0, 0, 2, 0, -3 * beta, 0, 4, 3, -3, 4, 0, 0;
  return b;
}
}  // namespace

TEST(PalmerForm, Eq53IsTheInverseOfEq47) {
  const double beta = 3.3;
  Mat4 inv;
  inv << 2, 0, 0, 1, 1.5, 0, 0, 1, 0, 0.5, 0, 0, 2 * beta, -2.0 / 3.0, 1.0 / 3.0, beta;
  EXPECT_LT((bp_eq47(beta).inverse() - inv).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(PalmerForm, Eq50NeedsHalfTheUxTerm) {
  // x_pf = Bp I (Eq. 47) with tau measured from t0 (so "Omega(dt - tau)" in Eqs. 50-51).
  // The particular solution int PhiM... in physical form: x_pf = int Phi(tf - t) B u dt.
  const Transfer tr;
  const auto p = make_plan(tr);
  const double dt = tr.tf - tr.t0;
  const int n = 20000;
  const double h = dt / n;
  Vec4 xp = Vec4::Zero();
  double i2 = 0, i3_half = 0, i3_print = 0, i4 = 0, i5 = 0;
  for (int i = 0; i <= n; ++i) {
    const double wgt = ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0;
    const double tau = h * i;
    const Vec2 u = u_at(p, tr.t0 + tau);
    xp += wgt * rc::hcw_stm(kW, dt - tau) * rc::hcw_input_matrix() * u;
    const double c = std::cos(kW * (dt - tau));
    const double s = std::sin(kW * (dt - tau));
    i2 += wgt * u(1);                                   // Eq. (49)
    i3_half += wgt * (u(1) * c - 0.5 * u(0) * s);       // Eq. (50) corrected
    i3_print += wgt * (u(1) * c - u(0) * s);            // Eq. (50) as printed
    i4 += wgt * (u(1) * s + 0.5 * u(0) * c);            // Eq. (51)
    i5 += wgt * (kW * u(1) * tau - 2.0 / 3.0 * u(0));   // Eq. (52)
  }
  const double beta = kW * dt;
  const Vec4 corr = bp_eq47(beta) * Vec4(i2, i3_half, i4, i5);
  const Vec4 print = bp_eq47(beta) * Vec4(i2, i3_print, i4, i5);
  EXPECT_LT((corr - xp).cwiseAbs().maxCoeff(), 1e-10 * xp.norm());
  EXPECT_GT((print - xp).cwiseAbs().maxCoeff(), 1e-3 * xp.norm());
}

TEST(PalmerForm, Eq59HoldsWithAPlusSignOnTheK4Term) {
  // T1 = lambda5 / beta (Eq. 58). With K from Eqs. (53)-(55) the Gramian T1 is reproduced
  // only if the K4 term of Eq. (59) enters with "+":
  //   lambda5 = (1/D) [ S K5 / (2 Omega) + 2/(beta Omega) (beta/2 cot(beta/2) - 4/3) K4 ].
  for (double scale : {0.7, 1.0, 1.6}) {
    Transfer tr;
    tr.tf = tr.t0 + scale * 8300.0;
    const auto p = make_plan(tr);
    const double b = p.beta;
    const Vec4 dxi = rc::to_modal(tr.xf) - rc::modal_stm(kW, tr.tf - tr.t0) * rc::to_modal(tr.x0);
    const Vec4 ixi = bp_eq47(b).inverse() * rc::modal_transform_inverse() * dxi;  // Eq. (54)
    const Vec4 ip(ixi(1), ixi(2), ixi(3), ixi(0));
    Mat4 rot;
    rot << std::cos(b / 2), std::sin(b / 2), 0, 0, -std::sin(b / 2), std::cos(b / 2), 0, 0, 0, 0,
        -2.0 / b, 1, 0, 0, 0, 1;
    const Vec4 k = rot * ip;  // Eq. (55)
    const double k4 = k(1) / std::sin(b / 2);
    const double k5 = k(2);
    const double s = ((b - std::sin(b)) + 0.25 * (b + std::sin(b))) / (1 - std::cos(b));
    const double cc = b / 2 / std::tan(b / 2) - 4.0 / 3.0;
    const double d = s * (b / 2 + 8 / (3 * b)) / (6 * kW * kW) - 4 / (b * b * kW * kW) * cc * cc;  // Eq. (60)
    const double l5_plus = (s * k5 / (2 * kW) + 2 / (b * kW) * cc * k4) / d;
    const double l5_print = (s * k5 / (2 * kW) - 2 / (b * kW) * cc * k4) / d;
    EXPECT_NEAR(l5_plus / b, p.T1, 1e-9 * std::fabs(p.T1)) << scale;
    EXPECT_GT(std::fabs(l5_print / b - p.T1), 1e-3 * std::fabs(p.T1)) << scale;
  }
}

TEST(MinEnergy, RejectsBadInput) {
  rc::MinEnergyPlan p;
  const Vec4 z = Vec4::Zero();
  EXPECT_EQ(rc::plan_min_energy(kW, 10.0, z, 5.0, z, p), Status::kInvalidInput);
  EXPECT_EQ(rc::plan_min_energy(-kW, 0.0, z, 5.0, z, p), Status::kInvalidInput);
  EXPECT_EQ(rc::plan_min_energy(kW, 0.0, Vec4(std::nan(""), 0, 0, 0), 5000.0, z, p),
            Status::kInvalidInput);
  EXPECT_EQ(rc::plan_min_energy(kW, 0.0, z, 0.5, z, p), Status::kSingularMatrix);
}
