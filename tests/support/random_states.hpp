// Random but physically valid formation states for property tests (seeded, reproducible).
#pragma once

#include <cmath>
#include <random>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/formation_keeping/attitude_constraints.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::test {

// The follower of Cho & Udwadia 2013, Section V (m = 6.5 kg, J = diag(1.88, 1.88, 1.1) kg m^2,
// rho0 = 2 km, alpha_i = beta_i = 0.002; J0 = 1 kg m^2, arbitrary), the vehicle the property
// tests exercise the law with.
inline gnc::fk::FormationKeepingConfig section_v_config() {
  gnc::fk::FormationKeepingConfig c;
  c.mass = 6.5;
  c.inertia = gnc::Vec3(1.88, 1.88, 1.1);
  c.j0 = 1.0;
  c.rho0 = 2000.0;
  for (auto& g : c.gains) {
    g = {0.002, 0.002};
  }
  return c;
}

struct RandomFormationState {
  gnc::fk::LeaderState leader;
  gnc::fk::FollowerState follower;
  gnc::fk::TargetState target;
};

class FormationStateGenerator {
 public:
  explicit FormationStateGenerator(unsigned seed) : rng_(seed) {}

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  gnc::Vec3 vec3(double scale) {
    std::normal_distribution<double> n(0.0, scale);
    return gnc::Vec3(n(rng_), n(rng_), n(rng_));
  }
  gnc::Vec4 unit_quaternion() {
    std::normal_distribution<double> n(0.0, 1.0);
    return gnc::Vec4(n(rng_), n(rng_), n(rng_), n(rng_)).normalized();
  }

  // Leader on a near-circular LEO orbit, follower 0.5-5 km away, body z within 60 deg of the
  // line of sight to the leader (far from the theta = 90 deg singularity), |u| = 1, u.u' = 0.
  RandomFormationState next() {
    RandomFormationState s;
    const double r = uniform(6.9e6, 7.5e6);
    const gnc::Vec3 rhat = vec3(1.0).normalized();
    gnc::Vec3 vhat = vec3(1.0);
    vhat = (vhat - vhat.dot(rhat) * rhat).normalized();
    s.leader.r = r * rhat;
    s.leader.v = std::sqrt(gnc::earth::kGM / r) * uniform(0.99, 1.01) * vhat + vec3(5.0);
    s.follower.X = s.leader.r + vec3(1.0).normalized() * uniform(500.0, 5000.0);
    s.follower.Xd = s.leader.v + vec3(2.0);
    s.target.pos = s.leader.r;
    s.target.vel = s.leader.v;
    s.target.acc = gnc::gravity_j2(s.leader.r);
    for (;;) {
      s.follower.u = unit_quaternion();
      const gnc::Vec3 los = gnc::quat_T(s.follower.u) * (s.target.pos - s.follower.X);
      if (gnc::fk::pointing_angle(los) < 60.0 * M_PI / 180.0) {
        break;
      }
    }
    gnc::Vec4 ud = vec3(1e-3).homogeneous();
    ud(3) = std::normal_distribution<double>(0.0, 1e-3)(rng_);
    s.follower.ud = ud - ud.dot(s.follower.u) * s.follower.u;
    return s;
  }

 private:
  std::mt19937_64 rng_;
};

}  // namespace fsw::test
