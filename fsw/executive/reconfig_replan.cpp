#include "executive/reconfig_replan.hpp"

#include <cmath>

#include "executive/packet_geometry.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"

namespace fsw::executive {
namespace {

constexpr double kPi = 3.14159265358979323846;

double wrap_pi(double a) {
  const double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return w <= -kPi ? w + 2.0 * kPi : w;
}

}  // namespace

gnc::Status replan_reconfiguration(const ReconfigConfig& config, const formation_sensor_t& m,
                                   const ReplanRequest& request, ReplanResult* out) {
  namespace rc = gnc::reconfiguration;
  const double w = config.omega;
  if (!(w > 0.0) || !std::isfinite(request.size_m) || !(request.size_m > 0.0) ||
      !std::isfinite(request.duration_s) || !(request.duration_s > 0.0) || !std::isfinite(request.lead_s) ||
      request.lead_s < 0.0) {
    return gnc::Status::kInvalidInput;
  }
  PlanarGeometry g;
  if (!planar_geometry(m, &g) || !g.planar || std::fabs(g.omega_leader - w) > 0.01 * w) {
    return gnc::Status::kInvalidInput;
  }
  const gnc::Vec3 rL = to_vec(m.leader_r);
  const gnc::Vec3 vL = to_vec(m.leader_v);
  const gnc::Vec3& xh = g.xh;
  const gnc::Vec3& yh = g.yh;
  const double omega_l = g.omega_leader;
  const gnc::Vec3& zh = g.zh;
  // In-plane relative state in the rotating frame: rho' seen from the frame = rho' - w x rho.
  const gnc::Vec3 rho = to_vec(m.X) - rL;
  const gnc::Vec3 rho_rot = (to_vec(m.Xd) - vL) - (omega_l * zh).cross(rho);
  const gnc::Vec4 x_c(rho.dot(xh), rho.dot(yh), rho_rot.dot(xh), rho_rot.dot(yh));
  const double psi_c = g.psi;
  if (!gnc::all_finite(x_c) || !std::isfinite(m.t)) {
    return gnc::Status::kInvalidInput;
  }

  const double period = 2.0 * kPi / w;
  const double earliest = m.t + request.lead_s;
  const double k_first = std::floor(earliest / period);
  const double deadline = earliest + request.duration_s;
  bool found = false;
  double best_end = 0.0;
  rc::ReconfigurationProblem best_pr{};
  double best_t0 = 0.0, best_tf = 0.0, best_epoch = 0.0;
  for (int j = 0; j < 2; ++j) {  // epochs k and k + 1
    const double epoch = (k_first + static_cast<double>(j)) * period;
    const double tau_c = m.t - epoch;
    rc::ReconfigurationProblem pr;
    pr.omega = w;
    pr.x_initial = rc::hcw_stm(w, -tau_c) * rc::to_scaled(x_c, w);  // Eq. (5) backwards
    pr.a_final = request.size_m;
    pr.psi_offset = wrap_pi(-(psi_c + w * tau_c));
    const double tau_min = earliest - epoch;
    const double tf_lo = (tau_min > 0.0 ? tau_min : 0.0) + 60.0;
    const double tf_hi = deadline - epoch;
    rc::EndTimeSolution sol;
    if (!(tf_hi > tf_lo) || rc::solve_end_time(pr, tf_lo, tf_hi, sol) != gnc::Status::kOk) {
      continue;
    }
    for (std::size_t i = 0; i < sol.count; ++i) {
      const double t0 = sol.t0[i];
      const double tf = sol.tf[i];
      if (t0 < tau_min || tf - t0 < 60.0 || tf > tf_hi) {
        continue;
      }
      if (!found || epoch + tf > best_end) {  // the longest window that ends in time: least energy
        found = true;
        best_end = epoch + tf;
        best_pr = pr;
        best_t0 = t0;
        best_tf = tf;
        best_epoch = epoch;
      }
    }
  }
  if (!found) {
    return gnc::Status::kNoSolution;
  }
  ReplanResult r;
  if (rc::plan_for_times(best_pr, best_t0, best_tf, r.plan) != gnc::Status::kOk) {
    return gnc::Status::kNoSolution;
  }
  r.epoch = best_epoch;
  r.psi_offset = best_pr.psi_offset;
  r.state_at_epoch = rc::to_physical(best_pr.x_initial, w);
  *out = r;
  return gnc::Status::kOk;
}

}  // namespace fsw::executive
