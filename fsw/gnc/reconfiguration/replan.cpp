#include "gnc/reconfiguration/replan.hpp"

#include <cmath>

#include "gnc/common/angles.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/planar_geometry.hpp"

namespace fsw::gnc::reconfiguration {
namespace {

constexpr double kMinWindowS = 60.0;  // shortest manoeuvre window considered

bool valid_request(double w, const ReplanRequest& q) {
  return w > 0.0 && std::isfinite(q.size_m) && q.size_m > 0.0 && std::isfinite(q.duration_s) &&
         q.duration_s > 0.0 && std::isfinite(q.lead_s) && q.lead_s >= 0.0;
}

// In-plane relative state [x, y, xdot, ydot] in the leader's rotating frame and the body angle
// psi at the measurement (rho' seen from the frame = rho' - w x rho).
bool measured_in_plane(double w, const Measurement& m, Vec4* x_c, double* psi_c) {
  PlanarGeometry g;
  if (!flyable_geometry(m.leader_r, m.leader_v, m.u, w, &g)) {
    return false;
  }
  const Vec3 rho = m.X - m.leader_r;
  const Vec3 rho_rot = (m.Xd - m.leader_v) - (g.omega_leader * g.zh).cross(rho);
  *x_c = Vec4(rho.dot(g.xh), rho.dot(g.yh), rho_rot.dot(g.xh), rho_rot.dot(g.yh));
  *psi_c = g.psi;
  return all_finite(*x_c) && std::isfinite(m.t);
}

struct Candidate {
  bool found = false;
  double end = 0.0;  // mission time of tf
  ReconfigurationProblem pr{};
  double t0 = 0.0, tf = 0.0, epoch = 0.0;
};

// Every Eq. (77) root for one epoch that starts after `earliest` and ends by `deadline`; the one
// ending last replaces *best if it ends later.
void scan_epoch(double w, double epoch, double t_c, const Vec4& x_c, double psi_c, double size_m,
                double earliest, double deadline, Candidate* best) {
  const double tau_c = t_c - epoch;
  ReconfigurationProblem pr;
  pr.omega = w;
  pr.x_initial = hcw_stm(w, -tau_c) * to_scaled(x_c, w);  // Eq. (5) backwards
  pr.a_final = size_m;
  pr.psi_offset = wrap_pi(-(psi_c + w * tau_c));
  const double tau_min = earliest - epoch;
  const double tf_lo = (tau_min > 0.0 ? tau_min : 0.0) + kMinWindowS;
  const double tf_hi = deadline - epoch;
  EndTimeSolution sol;
  if (!(tf_hi > tf_lo) || solve_end_time(pr, tf_lo, tf_hi, sol) != Status::kOk) {
    return;
  }
  for (std::size_t i = 0; i < sol.count; ++i) {
    const double t0 = sol.t0[i];
    const double tf = sol.tf[i];
    if (t0 < tau_min || tf - t0 < kMinWindowS || tf > tf_hi) {
      continue;
    }
    if (!best->found || epoch + tf > best->end) {  // the longest window that ends in time: least energy
      *best = Candidate{true, epoch + tf, pr, t0, tf, epoch};
    }
  }
}

}  // namespace

Status replan_reconfiguration(double omega, const Measurement& m, const ReplanRequest& request,
                              ReplanResult* out) {
  const double w = omega;
  Vec4 x_c;
  double psi_c = 0.0;
  if (!valid_request(w, request) || !measured_in_plane(w, m, &x_c, &psi_c)) {
    return Status::kInvalidInput;
  }
  const double period = 2.0 * kPi / w;
  const double earliest = m.t + request.lead_s;
  const double k_first = std::floor(earliest / period);
  const double deadline = earliest + request.duration_s;
  Candidate best;
  for (int j = 0; j < 2; ++j) {  // epochs k and k + 1
    const double epoch = (k_first + static_cast<double>(j)) * period;
    scan_epoch(w, epoch, m.t, x_c, psi_c, request.size_m, earliest, deadline, &best);
  }
  if (!best.found) {
    return Status::kNoSolution;
  }
  ReplanResult r;
  if (plan_for_times(best.pr, best.t0, best.tf, r.plan) != Status::kOk) {
    return Status::kNoSolution;
  }
  r.epoch = best.epoch;
  r.psi_offset = best.pr.psi_offset;
  r.state_at_epoch = to_physical(best.pr.x_initial, w);
  *out = r;
  return Status::kOk;
}

}  // namespace fsw::gnc::reconfiguration
