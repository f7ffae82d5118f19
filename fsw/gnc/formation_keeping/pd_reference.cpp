#include "gnc/formation_keeping/pd_reference.hpp"

#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::gnc::fk {
namespace {

// [r_L, v_L, d, d', u, u'] and its rate.
struct RefState {
  Vec3 r, v, d, dd;
  Vec4 u, ud;
};

RefState add(const RefState& x, const RefState& k, double s) {
  return RefState{x.r + s * k.r, x.v + s * k.v, x.d + s * k.d, x.dd + s * k.dd, x.u + s * k.u, x.ud + s * k.ud};
}

// The law at the reference state gives the controlled accelerations of Eq. (70)
// (d'' = X'' - r_L'').
Status reference_rate(const FormationKeepingConfig& fk, const TargetOffset& off, double t, const RefState& x,
                    RefState* k, ControlOutput* scratch) {
  const Vec3 aL = gravity_j2(x.r);
  LeaderState leader;
  leader.r = x.r;
  leader.v = x.v;
  FollowerState f;
  f.X = x.r + x.d;
  f.Xd = x.v + x.dd;
  f.u = x.u;
  f.ud = x.ud;
  const Status s = evaluate_formation_keeping(fk, t, leader, f, target_from_leader(leader, aL, off), scratch);
  k->r = x.v;
  k->v = aL;
  k->d = x.dd;
  k->dd = scratch->accel_X - aL;
  k->u = x.ud;
  k->ud = scratch->accel_u;
  return s;
}

}  // namespace

PdReference pd_reference_at(const Measurement& m) {
  PdReference r;
  r.d = m.X - m.leader_r;
  r.dd = m.Xd - m.leader_v;
  r.u = m.u;
  r.ud = m.ud;
  return r;
}

Status pd_reference_step(const FormationKeepingConfig& fk, const PdGains& gains, const TargetOffset& target,
                         const Measurement& m, double h, const HeldCommand& held, PdReference* ref,
                         PdResult* out, ControlOutput* scratch) {
  const Vec3 dX = m.X - m.leader_r;  // measured, relative to the leader
  const Vec3 dXd = m.Xd - m.leader_v;
  const double dt = m.dt;
  const RefState x0{m.leader_r, m.leader_v, ref->d, ref->dd, ref->u, ref->ud};
  RefState k1, k2, k3, k4;  // one RK4 step over m.dt
  Status s = reference_rate(fk, target, m.t, x0, &k1, scratch);
  if (s == Status::kOk) {
    s = reference_rate(fk, target, m.t + 0.5 * dt, add(x0, k1, 0.5 * dt), &k2, scratch);
  }
  if (s == Status::kOk) {
    s = reference_rate(fk, target, m.t + 0.5 * dt, add(x0, k2, 0.5 * dt), &k3, scratch);
  }
  if (s == Status::kOk) {
    s = reference_rate(fk, target, m.t + dt, add(x0, k3, dt), &k4, scratch);
  }

  // Error at t, and (midpoint hold) predicted at t + h: the reference with its controlled
  // acceleration, the follower with gravity and the previous command.
  Vec3 e = ref->d - dX;
  Vec3 ed = ref->dd - dXd;
  out->error = e;
  out->error_rate = ed;
  out->force.setZero();
  if (h > 0.0) {
    const Vec3 aF = gravity_j2(m.X) + held.force_eci / fk.mass;
    const Vec3 a_rel = k1.dd - (aF - k1.v);  // (X_ref'' - r_L'') - (X'' - r_L'')
    e += h * ed;
    ed += h * a_rel;
  }
  const Vec3 f = pd_addon_force(gains, e, ed, Vec3::Zero(), Vec3::Zero());
  if (s != Status::kOk) {
    return s;  // the caller restarts the reference from the next measured state
  }
  constexpr double k6 = 1.0 / 6.0;
  ref->d += dt * k6 * (k1.d + 2.0 * k2.d + 2.0 * k3.d + k4.d);
  ref->dd += dt * k6 * (k1.dd + 2.0 * k2.dd + 2.0 * k3.dd + k4.dd);
  ref->u += dt * k6 * (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u);
  ref->ud += dt * k6 * (k1.ud + 2.0 * k2.ud + 2.0 * k3.ud + k4.ud);
  // The reference stays relative to the leader: the next cycle adds it to the measured leader
  // (the leader's own RK4 step above only feeds the stages).
  out->force = f;
  return Status::kOk;
}

}  // namespace fsw::gnc::fk
