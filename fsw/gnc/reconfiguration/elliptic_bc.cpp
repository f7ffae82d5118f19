#include "gnc/reconfiguration/elliptic_bc.hpp"

#include <cmath>
#include <numbers>

#include "gnc/common/angles.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/modal.hpp"

namespace fsw::gnc::reconfiguration {

namespace {
constexpr double kMinDuration = 60.0;  // s; shorter manoeuvres are rejected
constexpr int kGoldenIterations = 60;
}  // namespace

double modal_angle(const Vec4& x_scaled) {
  const Vec4 xi = to_modal(x_scaled);
  return std::atan2(xi(1), xi(0));  // Eqs. (62)-(63)
}

Status elliptic_final_state(double omega, double t0, const Vec4& x0, double tf, double a_final,
                            Vec4& xf) {
  if (!all_finite(x0) || !all_finite(omega) || !all_finite(t0) || !all_finite(tf) ||
      !all_finite(a_final) || !(omega > 0.0) || !(tf > t0) || !(a_final > 0.0)) {
    return Status::kInvalidInput;
  }
  const double beta = omega * (tf - t0);
  const Vec4 xi0 = to_modal(x0);
  const Vec4 xih = modal_stm(omega, tf - t0) * xi0;   // Eqs. (64)-(65) and xi3h, xi4h
  const double gamma_f = std::atan2(xi0(1), xi0(0)) - beta;  // = gamma_0 - beta (see header)
  Vec4 xif;
  xif(0) = omega * a_final * std::cos(gamma_f);  // Eq. (62)
  xif(1) = omega * a_final * std::sin(gamma_f);  // Eq. (63)
  xif(2) = xih(2);                               // K5 = 0
  xif(3) = xih(3);                               // K2 = 0
  xf = from_modal(xif);
  return Status::kOk;
}

Status start_time_eq76(double omega, double gamma_initial, double tf, double& t0) {
  if (!all_finite(omega) || !all_finite(gamma_initial) || !all_finite(tf) || !(omega > 0.0)) {
    return Status::kInvalidInput;
  }
  const double period = 2.0 * kPi / omega;
  // Eq. (76) with beta = Omega (tf - t0): Omega (t0 + tf) / 2 = gamma_i (mod pi).
  const double base = 2.0 * gamma_initial / omega - tf;
  const double k = std::ceil(-base / period);
  double t = base + k * period;
  if (t >= period) {
    t -= period;
  }
  if (!(t >= 0.0) || !(tf - t >= kMinDuration)) {
    return Status::kNoSolution;
  }
  t0 = t;
  return Status::kOk;
}

Vec4 centred_ellipse_state(double omega, double x, double y) {
  return Vec4(x, y, 0.5 * omega * y, -2.0 * omega * x);
}

ReconfigurationProblem centred_ellipse_problem(double omega, double x, double y, double a_final,
                                               double psi_offset) {
  ReconfigurationProblem pr;
  pr.omega = omega;
  pr.x_initial = to_scaled(centred_ellipse_state(omega, x, y), omega);
  pr.a_final = a_final;
  pr.psi_offset = psi_offset;
  return pr;
}

Status plan_for_times(const ReconfigurationProblem& pr, double t0, double tf, MinEnergyPlan& plan) {
  if (!all_finite(pr.x_initial) || !(pr.omega > 0.0) || !all_finite(t0) || !(t0 >= 0.0)) {
    return Status::kInvalidInput;
  }
  const Vec4 x0 = hcw_stm(pr.omega, t0) * pr.x_initial;  // coast, Eq. (5)
  Vec4 xf;
  const Status st = elliptic_final_state(pr.omega, t0, x0, tf, pr.a_final, xf);
  if (st != Status::kOk) {
    return st;
  }
  return plan_min_energy(pr.omega, t0, x0, tf, xf, plan);
}

Status eq77_residual(const ReconfigurationProblem& pr, double tf, double& residual, double& t0) {
  double t_start = 0.0;
  Status st = start_time_eq76(pr.omega, modal_angle(pr.x_initial), tf, t_start);
  if (st != Status::kOk) {
    return st;
  }
  MinEnergyPlan plan;
  st = plan_for_times(pr, t_start, tf, plan);
  if (st != Status::kOk) {
    return st;
  }
  InputSample in;
  st = evaluate_input(plan, t_start, in);
  if (st != Status::kOk) {
    return st;
  }
  if (!(in.u.norm() > 0.0)) {
    return Status::kNoSolution;
  }
  const double psi_d0 = std::atan2(in.u(1), in.u(0));  // Eq. (74), quadrant-correct
  residual = wrap_pi(psi_d0 + pr.omega * t_start + pr.psi_offset);  // Eqs. (75), (77)
  t0 = t_start;
  return Status::kOk;
}

Status solve_end_time(const ReconfigurationProblem& pr, double tf_lo, double tf_hi,
                      EndTimeSolution& out) {
  if (!all_finite(tf_lo) || !all_finite(tf_hi) || !(tf_hi > tf_lo) || !(tf_lo > 0.0)) {
    return Status::kInvalidInput;
  }
  out = EndTimeSolution{};
  const double h = (tf_hi - tf_lo) / static_cast<double>(kEndTimeScanSamples);
  bool prev_ok = false;
  double prev_r = 0.0;
  double prev_t0 = 0.0;
  double best_abs = 1e300;
  double best_tf = 0.0;
  for (int i = 0; i <= kEndTimeScanSamples; ++i) {
    const double tf = tf_lo + h * static_cast<double>(i);
    double r = 0.0;
    double t0 = 0.0;
    const bool ok = eq77_residual(pr, tf, r, t0) == Status::kOk;
    if (ok && std::fabs(r) < best_abs) {
      best_abs = std::fabs(r);
      best_tf = tf;
    }
    // A bracket needs a sign change without a jump of t0 (new k in Eq. 76) or of the wrap.
    const bool bracket = ok && prev_ok && (r * prev_r <= 0.0) && std::fabs(r - prev_r) < 0.5 * kPi &&
                         std::fabs(t0 - (prev_t0 - h)) < 1e-6 * (1.0 + std::fabs(t0));
    if (bracket && out.count < kMaxEndTimeRoots) {
      double lo = tf - h;
      double hi = tf;
      double r_lo = prev_r;
      for (int it = 0; it < kBisectionIterations; ++it) {
        const double mid = 0.5 * (lo + hi);
        double rm = 0.0;
        double tm = 0.0;
        if (eq77_residual(pr, mid, rm, tm) != Status::kOk) {
          break;
        }
        if (rm * r_lo <= 0.0) {
          hi = mid;
        } else {
          lo = mid;
          r_lo = rm;
        }
      }
      const double root = 0.5 * (lo + hi);
      double rr = 0.0;
      double tr = 0.0;
      if (eq77_residual(pr, root, rr, tr) == Status::kOk && std::fabs(rr) < 1e-9) {
        out.tf[out.count] = root;
        out.t0[out.count] = tr;
        ++out.count;
      }
    }
    prev_ok = ok;
    prev_r = r;
    prev_t0 = t0;
  }
  if (out.count > 0) {
    return Status::kOk;
  }
  if (!(best_abs < 1e299)) {
    return Status::kNoSolution;
  }
  // Eq. (78): no exact root, accept the smallest initial error Gamma (golden-section refine).
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = best_tf - h;
  double b = best_tf + h;
  for (int it = 0; it < kGoldenIterations; ++it) {
    const double c = b - g * (b - a);
    const double d = a + g * (b - a);
    double rc = 1e300;
    double rd = 1e300;
    double tc = 0.0;
    if (eq77_residual(pr, c, rc, tc) != Status::kOk) {
      rc = 1e300;
    }
    if (eq77_residual(pr, d, rd, tc) != Status::kOk) {
      rd = 1e300;
    }
    if (std::fabs(rc) < std::fabs(rd)) {
      b = d;
    } else {
      a = c;
    }
  }
  double r = 0.0;
  double t0 = 0.0;
  const double tf = 0.5 * (a + b);
  if (eq77_residual(pr, tf, r, t0) != Status::kOk) {
    return Status::kNoSolution;
  }
  out.relaxed = true;
  out.relaxed_tf = tf;
  out.relaxed_t0 = t0;
  out.gamma = std::fabs(r);
  return Status::kOk;
}

}  // namespace fsw::gnc::reconfiguration
