#include "plant/reconfig_plant.hpp"

#include <algorithm>
#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/reference_angle.hpp"
#include "gnc/reconfiguration/relative_orbit.hpp"

namespace fsw::sim {

namespace rc = gnc::reconfiguration;
using Vec6 = gnc::Vec<6>;

double ReconfigPlantConfig::leader_radius() const { return std::cbrt(mu / (omega * omega)); }

ReconfigPlant::ReconfigPlant(const ReconfigPlantConfig& config, const ReconfigState& initial)
    : c_(config), s_(initial) {}

ReconfigStepUse ReconfigPlant::advance(double dt, const std::array<double, interfaces::kNumThrusters>& thrust_in,
                                       double* other, const ThrusterOverrides& stuck) {
  ReconfigStepUse use{};
  auto clip = [&](double f) {
    const double v = std::isfinite(f) ? f : 0.0;
    const double r = std::clamp(v, 0.0, c_.max_thrust);
    use.limited = use.limited || r != f;
    return r;
  };
  constexpr std::size_t kF1 = interfaces::kReconfigSlotF1, kF2 = interfaces::kReconfigSlotF2;
  use.f1_commanded = clip(thrust_in[kF1]);
  use.f2_commanded = clip(thrust_in[kF2]);
  use.f1 = stuck.forced[kF1] ? stuck.thrust[kF1] : use.f1_commanded;
  use.f2 = stuck.forced[kF2] ? stuck.thrust[kF2] : use.f2_commanded;
  double rest = 0.0;
  for (std::size_t i = 0; i < thrust_in.size(); ++i) {
    if (i != interfaces::kReconfigSlotF1 && i != interfaces::kReconfigSlotF2) rest += std::fabs(thrust_in[i]);
  }
  if (other != nullptr) *other = rest;
  const double accel = (use.f1 + use.f2) / c_.mass;                        // Eq. (32)
  const double psi_ddot = (c_.beta1 * use.f1 + c_.beta2 * use.f2) / c_.jz;  // Eqs. (30)-(31)
  const double w = c_.omega;
  const double R = c_.leader_radius();
  const double mu = c_.mu;
  auto deriv = [&](const Vec6& s) {
    // Eqs. (1)-(2), z = 0.
    const double rx = R + s(0);
    const double r2 = rx * rx + s(1) * s(1);
    const double r3 = r2 * std::sqrt(r2);
    Vec6 d;
    d << s(2), s(3),
        2.0 * w * s(3) + w * w * rx - mu * rx / r3 + accel * std::cos(s(4)),
        -2.0 * w * s(2) + w * w * s(1) - mu * s(1) / r3 + accel * std::sin(s(4)),
        s(5), psi_ddot;
    return d;
  };
  Vec6 s;
  s << s_.rel(0), s_.rel(1), s_.rel(2), s_.rel(3), s_.psi, s_.psi_dot;
  const int n = std::max(1, c_.substeps);
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Vec6 k1 = deriv(s);
    const Vec6 k2 = deriv(s + 0.5 * h * k1);
    const Vec6 k3 = deriv(s + 0.5 * h * k2);
    const Vec6 k4 = deriv(s + h * k3);
    s += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  s_.rel = s.head<4>();
  s_.psi = s(4);
  s_.psi_dot = s(5);
  s_.t += dt;
  use.energy = accel * accel * dt;
  use.delta_v = accel * dt;
  use.impulse = (use.f1 + use.f2) * dt;
  return use;
}

PlantState ReconfigPlant::eci_state() const {
  const double w = c_.omega;
  const double R = c_.leader_radius();
  const double th = w * s_.t;
  const gnc::Vec3 xh(std::cos(th), std::sin(th), 0.0);   // radial
  const gnc::Vec3 yh(-std::sin(th), std::cos(th), 0.0);  // along-track
  PlantState e;
  e.t = s_.t;
  e.leader_r = R * xh;
  e.leader_v = R * w * yh;
  const double x = s_.rel(0), y = s_.rel(1), xd = s_.rel(2), yd = s_.rel(3);
  e.X = e.leader_r + x * xh + y * yh;
  // Transport theorem: inertial velocity = v_L + rho_dot (leader frame) + Omega z x rho.
  e.Xd = e.leader_v + (xd - w * y) * xh + (yd + w * x) * yh;
  // Body x axis at the inertial angle theta + psi about z; u (ECI -> body, scalar first) of a
  // rotation by phi about z is [cos(phi/2), 0, 0, sin(phi/2)] (first row of T(u) = x_b in ECI).
  const double phi = th + s_.psi;
  e.u = gnc::Vec4(std::cos(0.5 * phi), 0.0, 0.0, std::sin(0.5 * phi));
  e.w = gnc::Vec3(0.0, 0.0, s_.psi_dot + w);
  return e;
}

double ReconfigPlant::orbit_size() const {
  rc::RelativeOrbit o;
  (void)rc::relative_orbit_from_state(s_.rel, c_.omega, o);
  return o.a;
}

double ReconfigPlant::inertial_attitude(double psi_offset) const {
  return rc::inertial_attitude(c_.omega, s_.t, s_.psi, psi_offset);
}

gnc::reconfiguration::ReconfigurationProblem reconfig_problem(const ReconfigPlantConfig& c,
                                                              const ReconfigScenario& sc) {
  return rc::centred_ellipse_problem(c.omega, sc.x_i, sc.y_i, sc.a_final, sc.psi_offset);
}

gnc::Status reconfig_initial_state(const ReconfigPlantConfig& c, const ReconfigScenario& sc,
                                   ReconfigState* out, rc::MinEnergyPlan* plan_out) {
  const double w = c.omega;
  const rc::ReconfigurationProblem pr = reconfig_problem(c, sc);
  rc::MinEnergyPlan plan;
  gnc::Status st = rc::plan_for_times(pr, sc.t0, sc.tf, plan);
  if (st != gnc::Status::kOk) return st;
  rc::InputSample in0;
  rc::ReferenceAngle ref0;
  st = rc::evaluate_input(plan, sc.t0, in0);
  if (st != gnc::Status::kOk) return st;
  st = rc::reference_angle(in0, ref0);
  if (st != gnc::Status::kOk) return st;
  out->t = sc.t0;
  out->rel = rc::to_physical(rc::hcw_stm(w, sc.t0) * pr.x_initial, w);  // coast, Eq. (5)
  out->psi = ref0.psi;
  out->psi_dot = -w;  // inertially fixed
  if (plan_out != nullptr) {
    *plan_out = plan;
  }
  return gnc::Status::kOk;
}

}  // namespace fsw::sim
