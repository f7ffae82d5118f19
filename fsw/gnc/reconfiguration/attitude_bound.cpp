#include "gnc/reconfiguration/attitude_bound.hpp"

#include <cmath>
#include <numbers>

#include "gnc/common/angles.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/reconfiguration/reference_angle.hpp"

namespace fsw::gnc::reconfiguration {

namespace {
constexpr int kMaxPeriodIndex = 32;  // bounded search over k in Eq. (79)
}  // namespace

double inertial_attitude(double omega, double t, double psi, double psi_offset) {
  return wrap_pi(omega * t + psi + psi_offset);  // Eq. (36), theta = Omega t
}

Status reference_inertial_attitude(const MinEnergyPlan& plan, double psi_offset, double t,
                                   InertialReference& out) {
  InputSample in;
  Status st = evaluate_input(plan, t, in);
  if (st != Status::kOk) {
    return st;
  }
  ReferenceAngle ref;
  st = reference_angle(in, ref);
  if (st != Status::kOk) {
    return st;
  }
  out.Psi = inertial_attitude(plan.omega, t, ref.psi, psi_offset);
  out.Psi_dot = plan.omega + ref.psi_dot;
  out.Psi_ddot = ref.psi_ddot;
  return Status::kOk;
}

Status attitude_bound(const MinEnergyPlan& plan, double psi_offset, AttitudeBound& out) {
  if (!(plan.omega > 0.0) || !(plan.tf > plan.t0) || !all_finite(psi_offset)) {
    return Status::kInvalidInput;
  }
  out = AttitudeBound{};
  const double w = plan.omega;
  const double ac = std::acos(-1.0 / 3.0);
  std::array<double, kMaxBoundCandidates> cand{};
  std::size_t n = 0;
  for (int k = -kMaxPeriodIndex; k <= kMaxPeriodIndex; ++k) {
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      // Eq. (79) plus the pi/Omega periodicity of the stationary points.
      const double tau = (2.0 * plan.Theta + static_cast<double>(sgn) * ac) / (2.0 * w) +
                         static_cast<double>(k) * kPi / w;
      const double t = plan.t0 + tau;
      if (t >= plan.t0 && t <= plan.tf) {
        if (n >= kMaxBoundCandidates) {
          return Status::kInvalidInput;  // manoeuvre longer than the supported 16 orbits
        }
        cand[n] = t;
        ++n;
      }
    }
  }
  out.candidates = n;
  InertialReference r;
  // End points belong to the exact bound (Psi(t0) = 0 only when Eq. 77 holds exactly).
  for (double t : {plan.t0, plan.tf}) {
    if (reference_inertial_attitude(plan, psi_offset, t, r) != Status::kOk) {
      return Status::kNoSolution;
    }
    if (std::fabs(r.Psi) > out.exact) {
      out.exact = std::fabs(r.Psi);
      out.t_exact = t;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (reference_inertial_attitude(plan, psi_offset, cand[i], r) != Status::kOk) {
      return Status::kNoSolution;
    }
    if (std::fabs(r.Psi) > out.estimated) {
      out.estimated = std::fabs(r.Psi);
      out.t_estimated = cand[i];
    }
    double t = cand[i];
    for (int it = 0; it < kNewtonIterations; ++it) {  // Newton on Psi_dot(t) = 0
      if (reference_inertial_attitude(plan, psi_offset, t, r) != Status::kOk ||
          !(std::fabs(r.Psi_ddot) > 0.0)) {
        break;
      }
      const double step = -r.Psi_dot / r.Psi_ddot;
      double t_next = t + step;
      if (t_next < plan.t0) {
        t_next = plan.t0;
      }
      if (t_next > plan.tf) {
        t_next = plan.tf;
      }
      const bool converged = std::fabs(t_next - t) < 1e-7;
      t = t_next;
      if (converged) {
        break;
      }
    }
    if (reference_inertial_attitude(plan, psi_offset, t, r) != Status::kOk) {
      return Status::kNoSolution;
    }
    if (std::fabs(r.Psi) > out.exact) {
      out.exact = std::fabs(r.Psi);
      out.t_exact = t;
    }
  }
  if (out.estimated > out.exact) {
    out.exact = out.estimated;  // cannot happen for converged Newton; keeps exact >= estimate
  }
  return Status::kOk;
}

}  // namespace fsw::gnc::reconfiguration
