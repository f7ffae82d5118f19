// Sample-and-hold prediction. The plant holds the command constant (in the body frame) over the
// control step [t, t + dt]. Evaluating the law at t would make the held force lag by half a
// step on average (the required force rotates with the orbit and the body turns by ~n_L dt).
// Instead the law is evaluated at the step's midpoint t + dt/2, on the state predicted there by
// a second-order Taylor step (gravity + the previous command for the translation, the previous
// controlled quaternion acceleration for the attitude), and the ECI force is rotated into the
// body frame with the predicted midpoint attitude. The midpoint value of a smooth command is its
// step average to O(dt^2), so the held command delivers the right impulse over the whole step.
#pragma once

#include "gnc/common/measurement.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"

namespace fsw::gnc::fk {

// Offset of the pointing target from the leader's centre (Section V points at the centre),
// with its rate and acceleration, ECI.
struct TargetOffset {
  Vec3 value = Vec3::Zero();  // m
  Vec3 rate = Vec3::Zero();   // m/s
  Vec3 accel = Vec3::Zero();  // m/s^2
};

// The target (Eq. 43) = the leader's centre plus the offset; aL is the leader's acceleration.
inline TargetState target_from_leader(const LeaderState& leader, const Vec3& aL, const TargetOffset& o) {
  TargetState t;
  t.pos = leader.r + o.value;
  t.vel = leader.v + o.rate;
  t.acc = aL + o.accel;
  return t;
}

// The command held over the previous step: ECI force and controlled quaternion acceleration.
struct HeldCommand {
  Vec3 force_eci = Vec3::Zero();  // N
  Vec4 accel_u = Vec4::Zero();    // 1/s^2
};

struct HoldPrediction {
  LeaderState leader{};
  FollowerState follower{};
};

// The measured state advanced by h (0: the state at t) with J2 gravity for the leader, J2
// gravity + held.force_eci / mass for the follower and held.accel_u for the attitude.
HoldPrediction predict_hold(const Measurement& m, double h, double mass, const HeldCommand& held);

}  // namespace fsw::gnc::fk
