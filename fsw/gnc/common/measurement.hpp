// A validated sensor sample in the GNC library's own types. The executive converts the wire
// packet (formation_sensor_t) to this once, at its boundary; nothing below it sees a wire struct.
#pragma once

#include <cstdint>

#include "gnc/common/types.hpp"

namespace fsw::gnc {

struct Measurement {
  std::int64_t step = 0;
  double t = 0.0;                      // s, mission time of the sample
  double dt = 0.0;                     // s, control step (the command is held over [t, t + dt])
  Vec3 leader_r = Vec3::Zero();        // m, ECI
  Vec3 leader_v = Vec3::Zero();        // m/s, ECI
  Vec3 X = Vec3::Zero();               // m, follower position, ECI
  Vec3 Xd = Vec3::Zero();              // m/s
  Vec4 u = Vec4(1.0, 0.0, 0.0, 0.0);   // follower attitude quaternion (ECI -> body)
  Vec4 ud = Vec4::Zero();              // its rate
};

}  // namespace fsw::gnc
