#include "reconfig_reference/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/relative_orbit.hpp"
#include "reconfig_reference/navigation.hpp"

namespace reconfig_sim {

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Status;
using fsw::gnc::Vec2;
using fsw::gnc::Vec4;
using Vec6 = fsw::gnc::Vec<6>;

namespace {

// Translational acceleration without control, per plant.
Vec2 free_accel(const SimConfig& c, const Vec6& s) {
  const double w = c.omega;
  if (c.plant == Plant::kHcw) {  // Eq. (3)
    return Vec2(3.0 * w * w * s(0) + 2.0 * w * s(3), -2.0 * w * s(2));
  }
  // Eqs. (1)-(2), in-plane (z = 0).
  const double rx = c.leader_radius + s(0);
  const double r2 = rx * rx + s(1) * s(1);
  const double r3 = r2 * std::sqrt(r2);
  return Vec2(2.0 * w * s(3) + w * w * rx - c.mu * rx / r3,
              -2.0 * w * s(2) + w * w * s(1) - c.mu * s(1) / r3);
}

struct Actuation {
  bool ideal = false;
  const rc::MinEnergyPlan* plan = nullptr;
  double f1 = 0.0;
  double f2 = 0.0;
};

Vec6 derivative(const SimConfig& c, const Actuation& a, double t, const Vec6& s) {
  Vec2 u;
  double psi_ddot = 0.0;
  if (a.ideal) {
    rc::InputSample in;
    (void)rc::evaluate_input(*a.plan, t, in);
    u = in.u;
  } else {
    u = rc::thrust_acceleration(c.vehicle, a.f1, a.f2, s(4));
    psi_ddot = rc::thrust_torque(c.vehicle, a.f1, a.f2) / c.vehicle.jz;  // Eqs. (30)-(31)
  }
  const Vec2 g = free_accel(c, s);
  Vec6 d;
  d << s(2), s(3), g(0) + u(0), g(1) + u(1), s(5), psi_ddot;
  return d;
}

Vec6 rk4(const SimConfig& c, const Actuation& a, double t, const Vec6& s, double h) {
  const Vec6 k1 = derivative(c, a, t, s);
  const Vec6 k2 = derivative(c, a, t + 0.5 * h, s + 0.5 * h * k1);
  const Vec6 k3 = derivative(c, a, t + 0.5 * h, s + 0.5 * h * k2);
  const Vec6 k4 = derivative(c, a, t + h, s + h * k3);
  return s + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

double usq(const rc::MinEnergyPlan& p, double t) {
  rc::InputSample in;
  (void)rc::evaluate_input(p, t, in);
  return in.u.squaredNorm();
}

}  // namespace

SimResult simulate(const SimConfig& c, const std::function<void(const SimRow&)>& on_row) {
  SimResult r;
  const double w = c.omega;
  rc::ReconfigurationProblem pr;
  pr.omega = w;
  pr.x_initial = rc::to_scaled(c.initial_state, w);
  pr.a_final = c.a_final;
  pr.psi_offset = c.psi_offset;
  r.status = rc::plan_for_times(pr, c.t0, c.tf, r.plan);
  if (r.status != Status::kOk) {
    return r;
  }
  r.status = rc::attitude_bound(r.plan, c.psi_offset, r.bound);
  if (r.status != Status::kOk) {
    return r;
  }
  r.J_plan = r.plan.cost;
  const Vec4 x0 = rc::to_physical(rc::hcw_stm(w, c.t0) * pr.x_initial, w);  // coast (Eq. 5)
  Vec4 xf_scaled;
  r.status = rc::elliptic_final_state(w, c.t0, rc::to_scaled(x0, w), c.tf, c.a_final, xf_scaled);
  if (r.status != Status::kOk) {
    return r;
  }
  r.target = rc::to_physical(xf_scaled, w);

  rc::InputSample in0;
  rc::ReferenceAngle ref0;
  (void)rc::evaluate_input(r.plan, c.t0, in0);
  r.status = rc::reference_angle(in0, ref0);
  if (r.status != Status::kOk) {
    return r;
  }
  r.Psi0 = rc::inertial_attitude(w, c.t0, ref0.psi, c.psi_offset);

  Vec6 s;
  s << x0(0), x0(1), x0(2), x0(3), ref0.psi,
      (c.initial_rate == InitialRate::kInertiallyFixed) ? -w : ref0.psi_dot;

  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  rc::MinEnergyPlan plan = r.plan;
  auto measure = [&](const Vec6& st) {
    return Vec4(st(0) + c.sigma_pos * nd(rng), st(1) + c.sigma_pos * nd(rng),
                st(2) + c.sigma_vel * nd(rng), st(3) + c.sigma_vel * nd(rng));
  };
  RelativeNavFilter nav;
  const bool navigating = c.replan_every > 0;
  if (navigating) {
    NavConfig nc;
    nc.omega = w;
    nc.sigma_pos = c.sigma_pos > 0.0 ? c.sigma_pos : 1e-3;
    nc.sigma_vel = c.sigma_vel > 0.0 ? c.sigma_vel : 1e-4;
    nc.sigma_acc = c.nav_sigma_acc;
    nav.init(nc, measure(s));
  }
  const long n_steps = static_cast<long>(std::ceil((c.tf - c.t0) / c.dt - 1e-9));
  r.min_thrust = 1e300;
  double t = c.t0;
  for (long k = 0; k < n_steps; ++k) {
    t = c.t0 + static_cast<double>(k) * c.dt;
    const double h = std::min(c.dt, c.tf - t);
    if (c.replan_every > 0 && k > 0 && k % c.replan_every == 0 && c.tf - t > c.replan_min_horizon) {
      const Vec4 meas = c.nav_filter ? nav.estimate() : measure(s);
      rc::MinEnergyPlan np;
      if (rc::plan_min_energy(w, t, rc::to_scaled(meas, w), c.tf, xf_scaled, np) == Status::kOk) {
        plan = np;
        ++r.replans;
      }
    }
    Actuation act;
    act.plan = &plan;
    act.ideal = c.ideal_actuation;
    Vec2 u_applied;
    double f1 = 0.0;
    double f2 = 0.0;
    if (c.ideal_actuation) {
      rc::InputSample in;
      rc::ReferenceAngle ref;
      (void)rc::evaluate_input(plan, t, in);
      (void)rc::reference_angle(in, ref);
      s(4) = ref.psi;  // perfect tracking
      s(5) = ref.psi_dot;
      u_applied = in.u;
      f1 = f2 = 0.5 * c.vehicle.mass * ref.accel;  // zero torque needed
      r.min_thrust = std::min(r.min_thrust, f1);
      r.J_applied += h / 6.0 * (usq(plan, t) + 4.0 * usq(plan, t + 0.5 * h) + usq(plan, t + h));
    } else {
      rc::StepOutput out;
      r.status = rc::controller_step(plan, c.vehicle, c.step, t, {s(4), s(5)}, out);
      if (r.status != Status::kOk) {
        return r;
      }
      r.min_thrust = std::min({r.min_thrust, out.allocation.f1_raw, out.allocation.f2_raw});
      if (out.allocation.negative_requested) {
        ++r.negative_steps;
      }
      if (out.torque_limited) {
        ++r.limited_steps;
        r.last_limited_t = t;
      }
      f1 = out.allocation.f1;
      f2 = out.allocation.f2;
      act.f1 = f1;
      act.f2 = f2;
      u_applied = rc::thrust_acceleration(c.vehicle, f1, f2, s(4));
      r.J_applied += u_applied.squaredNorm() * h;  // exact for the zero-order-hold thrust
    }
    const double Psi = rc::inertial_attitude(w, t, s(4), c.psi_offset);
    r.max_abs_Psi = std::max(r.max_abs_Psi, std::fabs(Psi));
    if (on_row) {
      on_row(SimRow{t, s(0), s(1), s(2), s(3), s(4), Psi, u_applied(0), u_applied(1), f1, f2});
    }
    s = rk4(c, act, t, s, h);
    if (navigating) {
      nav.step(h, u_applied, measure(s));
    }
    ++r.steps;
  }
  r.final_state = Vec4(s(0), s(1), s(2), s(3));
  rc::RelativeOrbit orb;
  (void)rc::relative_orbit_from_state(r.final_state, w, orb);
  r.final_a = orb.a;
  const Vec4 e = r.final_state - r.target;
  r.final_state_error = std::sqrt(e(0) * e(0) + e(1) * e(1) + (e(2) / w) * (e(2) / w) +
                                  (e(3) / w) * (e(3) / w));
  if (on_row) {
    const double Psi = rc::inertial_attitude(w, c.tf, s(4), c.psi_offset);
    on_row(SimRow{c.tf, s(0), s(1), s(2), s(3), s(4), Psi, 0.0, 0.0, 0.0, 0.0});
  }
  return r;
}

}  // namespace reconfig_sim
