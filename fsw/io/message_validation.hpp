// Validation of every LCM message the flight software accepts. A message that fails is
// dropped and counted by the caller; the reason is reported so that it can be counted per cause.
#pragma once

#include <cstdint>

extern "C" {
#include "formation_sensor_t.h"
}

namespace fsw::io {

enum class SensorCheck : std::uint8_t {
  kOk = 0,
  kNotFinite,        // a NaN/Inf anywhere
  kStaleStep,        // step not greater than the last accepted one
  kBadPeriod,        // dt outside [min_dt, max_dt]
  kTimeMismatch,     // t != step * dt
  kQuaternionNorm,   // | |u|^2 - 1 | above tolerance
  kOutOfRange,       // radius below the Earth's surface or beyond limits, speed too high
  kSeparation,       // leader-follower distance above the limit
  kStepJump,         // step more than max_step_gap after the last accepted one
  kJumpWhileLive,    // a step past the next one while the plant's stream is live (GncCycle)
  kCount,            // number of reasons (array size)
};
const char* to_string(SensorCheck c);

struct SensorLimits {
  double min_dt = 1e-3;                 // s
  double max_dt = 60.0;                 // s
  double time_tolerance = 1e-6;         // s
  double quaternion_norm_tolerance = 1e-3;
  double min_radius = 6.3e6;            // m (below the Earth's surface)
  double max_radius = 1.0e8;            // m
  double max_speed = 2.0e4;             // m/s
  double max_separation = 1.0e5;        // m
  double max_quaternion_rate = 1.0;     // 1/s
  // The lockstep plant sends one packet per step: the next step is last + 1. A step in
  // [last + 2, last + max_step_gap] is a lost datagram or two only once the stream has been
  // silent (GncCycle); a step beyond that is a kStepJump, followed only after the same silence
  // and resync_packets consecutive such packets within the gap (docs/sil.md, "Validation").
  std::int64_t max_step_gap = 20;
  std::uint32_t resync_packets = 5;
};

// last_step < 0: nothing accepted yet (any step >= 0 may start the run).
SensorCheck validate_sensor(const formation_sensor_t& m, const SensorLimits& lim,
                            std::int64_t last_step);


}  // namespace fsw::io
