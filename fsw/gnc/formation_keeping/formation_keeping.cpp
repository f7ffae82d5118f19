#include "gnc/formation_keeping/formation_keeping.hpp"

#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/common/finite.hpp"
#include "gnc/formation_keeping/attitude_constraints.hpp"
#include "gnc/formation_keeping/control_law.hpp"
#include "gnc/formation_keeping/orbit_constraints.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::gnc::fk {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798;

bool config_valid(const FormationKeepingConfig& c) {
  bool ok = c.gravity.gm > 0.0 && c.gravity.radius > 0.0 && all_finite(c.gravity.j2) &&
            all_finite(c.mass) && c.mass > 0.0 && all_finite(c.inertia) &&
            c.inertia.minCoeff() > 0.0 && all_finite(c.j0) && c.j0 > 0.0 &&
            all_finite(c.rho0) && c.rho0 > 0.0 && all_finite(c.rho0_rate) && all_finite(c.rho0_accel) &&
            all_finite(c.omega0) && all_finite(c.phase0);
  for (const BaumgarteGains& g : c.gains) {
    ok = ok && all_finite(g.alpha) && all_finite(g.beta);
  }
  return ok;
}

bool states_valid(double t, const LeaderState& l, const FollowerState& f, const TargetState& tg) {
  return all_finite(t) && all_finite(l.r) && all_finite(l.v) && all_finite(f.X) &&
         all_finite(f.Xd) && all_finite(f.u) && all_finite(f.ud) && all_finite(tg.pos) &&
         all_finite(tg.vel) && all_finite(tg.acc) && l.r.norm() > 0.0 &&
         l.r.cross(l.v).norm() > 0.0 && f.X.norm() > 0.0;
}

// Rows [first, first + count) of the configured gains (orbit rows first, then attitude).
BaumgarteGainSet gains_of(const FormationKeepingConfig& c, int first, int count) {
  BaumgarteGainSet g{};
  for (int i = 0; i < count; ++i) {
    g.alpha[i] = c.gains[static_cast<std::size_t>(first + i)].alpha;
    g.beta[i] = c.gains[static_cast<std::size_t>(first + i)].beta;
  }
  return g;
}

template <int S>
Status evaluate_with(const OrbitConstraintRows<S>& orbit,
                     const AttitudeConstraintRows& att, const UnconstrainedPlant& plant,
                     ControlOutput* out) {
  ControlLawResult r;
  const Status s = closed_form_control<S>(orbit, att, plant, &r);
  if (s != Status::kOk) {
    return s;
  }
  out->force_eci = r.force;
  out->torque_quat = r.torque_quat;
  out->torque_body = r.torque_body;
  out->accel_X = r.accel_X;
  out->accel_u = r.accel_u;
  out->alpha0 = r.alpha0;
  out->separation = r.separation;
  out->separation_rank = r.separation_rank;
  out->num_constraints = S + 3;
  for (int i = 0; i < S; ++i) {
    out->phi[static_cast<std::size_t>(i)] = orbit.phi(i);
    out->phi_dot[static_cast<std::size_t>(i)] = orbit.phi_dot(i);
  }
  for (int i = 0; i < 3; ++i) {
    out->phi[static_cast<std::size_t>(S + i)] = att.phi(i);
    out->phi_dot[static_cast<std::size_t>(S + i)] = att.phi_dot(i);
  }
  return Status::kOk;
}

// Pointing check (theta = 90 deg makes A22 lose rank, Appendix A), then the law for s rows.
template <int S, typename OrbitRows>
Status evaluate_kind(const FormationKeepingConfig& c, const FollowerState& f,
                     const PointingTarget& tgt, const UnconstrainedPlant& plant,
                     const OrbitRows& orbit_rows, ControlOutput* out) {
  const AttitudeConstraintRows att =
      attitude_constraints(f.X, f.Xd, f.u, f.ud, tgt, gains_of(c, S, 3));
  out->errors.e3_deg = pointing_angle(att.los_body) * kRadToDeg;
  if (!(att.los_body.z() > c.min_cos_theta * att.los_body.norm())) {
    return Status::kPointingSingular;
  }
  return evaluate_with<S>(orbit_rows(), att, plant, out);
}

}  // namespace

Status evaluate_formation_keeping(const FormationKeepingConfig& config, double t,
                                  const LeaderState& leader, const FollowerState& follower,
                                  const TargetState& target, ControlOutput* out) {
  *out = ControlOutput{};
  if (!config_valid(config) || !states_valid(t, leader, follower, target)) {
    out->status = Status::kInvalidInput;
    return out->status;
  }
  const double norm_err = follower.u.squaredNorm() - 1.0;
  if (!(std::fabs(norm_err) <= config.quaternion_norm_tolerance)) {
    out->status = Status::kNonUnitQuaternion;
    return out->status;
  }

  const LeaderKinematics lk = leader_kinematics_j2(leader.r, leader.v, config.gravity);
  const HillFrame hill = hill_frame(lk);
  const HillRelative rel = hill_relative(hill, lk, follower.X, follower.Xd);
  const PointingTarget tgt{target.pos, target.vel, target.acc};

  UnconstrainedPlant plant;
  plant.mass = config.mass;
  plant.a1 = gravity_j2(follower.X, config.gravity);                                   // Eq. (15)
  plant.a2 = quat_free_acceleration(follower.u, follower.ud, config.inertia);  // Eq. (27)
  plant.Mu_inv = quat_mass_matrix_inverse(follower.u, config.j0, config.inertia);
  plant.E1 = quat_E1(follower.u);
  plant.inertia = config.inertia;

  // Fig. 8 errors (computed before any failure so that telemetry always has them).
  out->errors.e1 = std::hypot(rel.p(1), rel.p(2)) - config.rho0;
  out->errors.e2 = 2.0 * rel.p(0) - rel.p(2);
  out->errors.e4 = norm_err;
  const RadiusProfile radius{config.rho0, config.rho0_rate, config.rho0_accel};

  const Status s =
      config.orbit == OrbitConstraintKind::kProjectedCircularOrbit
          ? evaluate_kind<2>(config, follower, tgt, plant,
                             [&] { return pco_constraints(hill, rel, radius, gains_of(config, 0, 2)); },
                             out)
          : evaluate_kind<3>(config, follower, tgt, plant,
                             [&] {
                               return three_axis_constraints(hill, rel, t, radius, config.omega0,
                                                             config.phase0, gains_of(config, 0, 3));
                             },
                             out);
  if (s != Status::kOk) {
    const ConstraintErrors keep = out->errors;
    *out = ControlOutput{};
    out->errors = keep;
  }
  out->status = s;
  return s;
}

}  // namespace fsw::gnc::fk
