// Formation keeping with attitude requirements (Cho & Udwadia, JGCD 2013): one call that
// evaluates the explicit Udwadia-Kalaba control force and torque of a follower about a
// J2-perturbed leader. This is the entry point the flight executive uses; the pieces it is
// built from (gravity, Hill frame, quaternion dynamics, constraints, control law) live in
// their own headers.
#pragma once

#include <array>

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"
#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::gnc::fk {

// Generalised coordinates q = [X; u] of Eq. (14) and their rates, ECI / scalar-first quaternion.
struct FollowerState {
  Vec3 X = Vec3::Zero();    // position, ECI, m
  Vec3 Xd = Vec3::Zero();   // velocity, ECI, m/s
  Vec4 u = Vec4(1, 0, 0, 0);  // attitude quaternion (u0 scalar), ECI -> body per Eq. (42)
  Vec4 ud = Vec4::Zero();   // quaternion rate, 1/s
};

// The leader's ECI position and velocity; its acceleration and jerk follow from the J2 model.
struct LeaderState {
  Vec3 r = Vec3::Zero();
  Vec3 v = Vec3::Zero();
};

// The pointing target (Eq. 43): position, velocity and acceleration, ECI.
struct TargetState {
  Vec3 pos = Vec3::Zero();
  Vec3 vel = Vec3::Zero();
  Vec3 acc = Vec3::Zero();
};

struct BaumgarteGains {  // Eq. (8)-(9): phi'' + alpha phi' + beta phi = 0
  double alpha = 0.0;
  double beta = 0.0;
};

enum class OrbitConstraintKind : std::uint8_t {
  kProjectedCircularOrbit,  // Eqs. (34)-(41): y^2 + z^2 = rho0^2, 2x = z (s = 2)
  kThreeAxis,               // Section IV case 1: y = rho0 cos w0 t, z = rho0 sin w0 t, 2x = z (s = 3)
};


// Neutral defaults: the vehicle and the formation come from a scenario (the law refuses a
// non-positive mass, inertia or radius with kInvalidInput).
struct FormationKeepingConfig {
  GravityModel gravity{};                // Eq. (15) constants
  double mass = 0.0;                     // kg
  Vec3 inertia = Vec3::Zero();           // principal moments, kg m^2 (Eq. 19)
  double j0 = 1.0;                       // arbitrary positive J0 of Eq. (19), kg m^2
  OrbitConstraintKind orbit = OrbitConstraintKind::kProjectedCircularOrbit;
  double rho0 = 0.0;                     // m
  double rho0_rate = 0.0;                // m/s, d(rho0)/dt during a commanded change (paper: 0)
  double rho0_accel = 0.0;               // m/s^2, d2(rho0)/dt2
  double omega0 = 0.0;                   // rad/s, three-axis case only
  double phase0 = 0.0;                   // rad, three-axis case: y = rho0 cos(w0 t + phase0)
  // Gains per constraint: orbit rows first (2 or 3), then pointing (2) and unit norm (1).
  std::array<BaumgarteGains, 6> gains{};
  double quaternion_norm_tolerance = 1e-3;  // |u|^2 - 1 beyond this is rejected
  double min_cos_theta = 1e-6;              // cos(theta) below this: pointing singular
};

struct ConstraintErrors {  // the paper's Fig. 8 errors
  double e1 = 0.0;      // sqrt((R2 X)^2 + (R3 X)^2) - rho0, m
  double e2 = 0.0;      // 2(R1 X - r_L) - R3 X, m
  double e3_deg = 0.0;  // angle between body z and T xi, deg
  double e4 = 0.0;      // |u|^2 - 1
};

struct ControlOutput {
  Status status = Status::kOk;
  Vec3 force_eci = Vec3::Zero();      // F^C, N (Eq. 63)
  Vec4 torque_quat = Vec4::Zero();    // Gamma_u^C, generalised quaternion torque (Eq. 56)
  Vec3 torque_body = Vec3::Zero();    // Gamma^C = 1/2 E1 Gamma_u^C, N m (Eq. 32)
  Vec3 accel_X = Vec3::Zero();        // controlled X'' (Eq. 70)
  Vec4 accel_u = Vec4::Zero();        // controlled u'' (Eq. 70)
  Vec3 alpha0 = Vec3::Zero();         // Eq. (58)
  Vec3 separation = Vec3::Zero();     // P1 A21^T alpha_{0,A} (Eq. 74; Fig. 10)
  int separation_rank = 0;            // rank(P1 A21^T) (Table 1)
  ConstraintErrors errors{};
  std::array<double, 6> phi{};        // constraint values (orbit rows, pointing, norm)
  std::array<double, 6> phi_dot{};
  int num_constraints = 0;            // s + 3
};

// Evaluates Eq. (63) at time t. Returns the status also stored in out->status; on failure the
// force and torque in *out are zero (a safe command), never NaN.
Status evaluate_formation_keeping(const FormationKeepingConfig& config, double t,
                                  const LeaderState& leader, const FollowerState& follower,
                                  const TargetState& target, ControlOutput* out);

}  // namespace fsw::gnc::fk
