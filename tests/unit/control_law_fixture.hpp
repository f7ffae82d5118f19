// Builds the pieces of the control law for one random state, as evaluate_formation_keeping does.
#pragma once

#include "gnc/attitude/quaternion.hpp"
#include "gnc/formation_keeping/control_law.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "gnc/orbit/hill_frame.hpp"
#include "support/random_states.hpp"

namespace fsw::test {

struct LawPieces {
  gnc::fk::OrbitConstraintRows<2> pco;
  gnc::fk::OrbitConstraintRows<3> three;
  gnc::fk::AttitudeConstraintRows att;
  gnc::fk::UnconstrainedPlant plant;
};

inline LawPieces law_pieces(const RandomFormationState& s, double mass = 6.5,
                            const gnc::Vec3& inertia = gnc::Vec3(1.88, 1.88, 1.1)) {
  namespace fk = gnc::fk;
  const gnc::LeaderKinematics lk = gnc::leader_kinematics_j2(s.leader.r, s.leader.v);
  const gnc::HillFrame hill = gnc::hill_frame(lk);
  const fk::HillRelative rel = fk::hill_relative(hill, lk, s.follower.X, s.follower.Xd);
  const fk::OrbitGains og{{0.002, 0.003, 0.004}, {0.002, 0.001, 0.005}};
  const fk::AttitudeGains ag{{0.002, 0.004, 0.003}, {0.002, 0.001, 0.006}};
  LawPieces p;
  p.pco = fk::pco_constraints(hill, rel, {2000.0}, og);
  p.three = fk::three_axis_constraints(hill, rel, 100.0, {2000.0}, 1.0381e-3, 0.0, og);
  const fk::PointingTarget tg{s.target.pos, s.target.vel, s.target.acc};
  p.att = fk::attitude_constraints(s.follower.X, s.follower.Xd, s.follower.u, s.follower.ud, tg, ag);
  p.plant.mass = mass;
  p.plant.a1 = gnc::gravity_j2(s.follower.X);
  p.plant.a2 = gnc::quat_free_acceleration(s.follower.u, s.follower.ud, inertia);
  p.plant.Mu_inv = gnc::quat_mass_matrix_inverse(s.follower.u, 1.0, inertia);
  p.plant.E1 = gnc::quat_E1(s.follower.u);
  p.plant.inertia = inertia;
  return p;
}

}  // namespace fsw::test
