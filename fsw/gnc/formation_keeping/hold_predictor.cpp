#include "gnc/formation_keeping/hold_predictor.hpp"

#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::gnc::fk {

HoldPrediction predict_hold(const Measurement& m, double h, double mass, const HeldCommand& held) {
  const Vec3 aL = gravity_j2(m.leader_r);
  const Vec3 aF = gravity_j2(m.X) + held.force_eci / mass;
  HoldPrediction p;
  p.leader.r = m.leader_r + m.leader_v * h + 0.5 * h * h * aL;
  p.leader.v = m.leader_v + aL * h;
  p.follower.X = m.X + m.Xd * h + 0.5 * h * h * aF;
  p.follower.Xd = m.Xd + aF * h;
  p.follower.u = m.u + m.ud * h + 0.5 * h * h * held.accel_u;
  p.follower.ud = m.ud + held.accel_u * h;
  return p;
}

}  // namespace fsw::gnc::fk
