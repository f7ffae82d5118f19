#include "gnc/reconfiguration/min_energy.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "gnc/common/angles.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/reconfiguration/modal.hpp"

namespace fsw::gnc::reconfiguration {

namespace {
constexpr double kMinBeta = 1e-3;  // rad; below this the Gramian is numerically singular

}  // namespace

Mat4 scaled_modal_gramian(double b) {
  const double s = std::sin(b);
  const double c = std::cos(b);
  const double s2 = std::sin(2.0 * b);
  Mat4 w;  // Omega * W(beta), Eq. (41) Gramian
  w(0, 0) = 2.5 * b + 0.75 * s2;
  w(0, 1) = -1.5 * s * s;
  w(0, 2) = 8.0 - 8.0 * c - 6.0 * b * s;
  w(0, 3) = -2.0 * s;
  w(1, 1) = 2.5 * b - 0.75 * s2;
  w(1, 2) = 8.0 * s - 6.0 * b * c;
  w(1, 3) = 2.0 - 2.0 * c;
  w(2, 2) = b * (3.0 * b * b + 4.0);
  w(2, 3) = 1.5 * b * b;
  w(3, 3) = b;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < i; ++j) {
      w(i, j) = w(j, i);
    }
  }
  return w;
}

Status plan_min_energy(double omega, double t0, const Vec4& x0, double tf, const Vec4& xf,
                       MinEnergyPlan& out) {
  if (!all_finite(omega) || !all_finite(t0) || !all_finite(tf) || !all_finite(x0) ||
      !all_finite(xf) || !(omega > 0.0) || !(tf > t0)) {
    return Status::kInvalidInput;
  }
  const double beta = omega * (tf - t0);
  if (beta < kMinBeta) {
    return Status::kSingularMatrix;
  }
  const Vec4 xi0 = to_modal(x0);
  const Vec4 xif = to_modal(xf);
  const Vec4 dxi = xif - modal_stm(omega, tf - t0) * xi0;
  const Mat4 ws = scaled_modal_gramian(beta);
  const Eigen::LDLT<Mat4> ldlt(ws);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) {
    return Status::kSingularMatrix;
  }
  // W = ws / Omega  =>  nu = Omega ws^-1 dxi.
  const Vec4 nu = omega * ldlt.solve(dxi);
  if (!all_finite(nu)) {
    return Status::kSingularMatrix;
  }
  out.omega = omega;
  out.t0 = t0;
  out.tf = tf;
  out.beta = beta;
  out.nu = nu;
  out.T1 = 3.0 * nu(2);
  out.T0 = nu(3) + beta * out.T1;
  out.Lambda = 2.0 * std::hypot(nu(0), nu(1));
  out.Theta = wrap_pi(beta + std::atan2(nu(1), nu(0)) + std::numbers::pi);
  out.cost = dxi.dot(nu);  // J_min = dxi^T W^-1 dxi (Eq. 41 at the optimum)
  return Status::kOk;
}

Status evaluate_input(const MinEnergyPlan& p, double t, InputSample& out) {
  if (!all_finite(t) || !(p.omega > 0.0)) {
    return Status::kInvalidInput;
  }
  const double w = p.omega;
  const double tau = t - p.t0;
  const double ph = w * tau - p.Theta;
  const double c = std::cos(ph);
  const double s = std::sin(ph);
  const double half_l = 0.5 * p.Lambda;
  out.u(0) = (2.0 / 3.0) * p.T1 + half_l * s;        // Eq. (56)
  out.u(1) = p.T0 - p.T1 * w * tau + p.Lambda * c;   // Eq. (57)
  out.u_dot(0) = half_l * w * c;
  out.u_dot(1) = -p.T1 * w - p.Lambda * w * s;
  out.u_ddot(0) = -half_l * w * w * s;
  out.u_ddot(1) = -p.Lambda * w * w * c;
  return Status::kOk;
}

Vec2 gramian_input(const MinEnergyPlan& p, double t) {
  const Mat4 phi_t = modal_stm(p.omega, p.tf - t).transpose();
  return modal_input_matrix().transpose() * (phi_t * p.nu);
}

double input_energy(const MinEnergyPlan& p, double ta, double tb) {
  const double w = p.omega;
  const double a1 = (2.0 / 3.0) * p.T1;
  const double l = p.Lambda;
  // tau measured from t0; phase p(tau) = w tau - Theta.
  const double ta_ = ta - p.t0;
  const double tb_ = tb - p.t0;
  const double pa = w * ta_ - p.Theta;
  const double pb = w * tb_ - p.Theta;
  const double len = tb_ - ta_;
  const double int_sin = (std::cos(pa) - std::cos(pb)) / w;
  const double int_cos = (std::sin(pb) - std::sin(pa)) / w;
  const double int_s2 = 0.5 * len - (std::sin(2.0 * pb) - std::sin(2.0 * pa)) / (4.0 * w);
  const double int_c2 = 0.5 * len + (std::sin(2.0 * pb) - std::sin(2.0 * pa)) / (4.0 * w);
  // int tau cos(p) dtau = [tau sin(p)/w + cos(p)/w^2]
  const double int_tcos = (tb_ * std::sin(pb) + std::cos(pb) / w) / w -
                          (ta_ * std::sin(pa) + std::cos(pa) / w) / w;
  // int (T0 - T1 w tau)^2 dtau
  const double g = p.T1 * w;
  const double int_lin2 = p.T0 * p.T0 * len - p.T0 * g * (tb_ * tb_ - ta_ * ta_) +
                          g * g * (tb_ * tb_ * tb_ - ta_ * ta_ * ta_) / 3.0;
  const double jx = a1 * a1 * len + a1 * l * int_sin + 0.25 * l * l * int_s2;
  const double jy = int_lin2 + 2.0 * l * (p.T0 * int_cos - g * int_tcos) + l * l * int_c2;
  return jx + jy;
}

}  // namespace fsw::gnc::reconfiguration
