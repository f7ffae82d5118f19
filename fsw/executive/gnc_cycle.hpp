// The control rate group's work, free of I/O: validate the sensor packet, run the active mode's
// law, allocate to thrusters, and produce the command set to put on the bus. No heap, no
// exceptions; every rejection and failure is counted.
//
// Sample-and-hold. The plant holds the command constant (in the body frame) over the control
// step [t, t + dt]. Evaluating the law at t would make the held force lag by half a step on
// average (the required force rotates with the orbit and the body turns by ~n_L dt). Instead the
// law is evaluated at the step's midpoint t + dt/2, on the state predicted there by a
// second-order Taylor step (gravity + the previous command for the translation, the previous
// controlled quaternion acceleration for the attitude), and the ECI force is rotated into the
// body frame with the predicted midpoint attitude. The midpoint value of a smooth command is its
// step average to O(dt^2), so the held command delivers the right impulse over the whole step.
#pragma once

#include <array>
#include <cstdint>

#include "executive/allocation.hpp"
#include "executive/modes.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "io/can_codec.hpp"
#include "io/message_validation.hpp"

namespace fsw::executive {

struct GncConfig {
  gnc::fk::FormationKeepingConfig fk{};
  io::SensorLimits limits{};
  double max_thrust = 0.01;         // N per thruster (below the bus's 16.777 mN maximum)
  std::uint32_t stale_limit = 5;    // ticks without a valid packet before SAFE
  std::uint32_t failure_limit = 3;  // consecutive law failures before SAFE
  bool midpoint_hold = true;        // see the header comment
  Mode initial_mode = Mode::kStandby;  // mode entered after BOOT
};

struct GncCounters {
  std::uint32_t sensor_accepted = 0;
  std::array<std::uint32_t, static_cast<std::size_t>(io::SensorCheck::kCount)> sensor_rejected{};
  std::uint32_t stale_ticks = 0;
  std::uint32_t gnc_failures = 0;
  std::uint32_t saturations = 0;
  std::uint32_t encode_failures = 0;
  std::uint32_t sensor_rejected_total() const {
    std::uint32_t n = 0;
    for (auto v : sensor_rejected) n += v;
    return n;
  }
};

struct CycleOutput {
  bool command_ready = false;   // a command set for step `step` is in `frames`
  std::int64_t step = -1;
  double t = 0.0;
  io::ThrusterCommand command{};
  std::array<io::CanFrame, interfaces::can::kThrCmdFrames> frames{};
  gnc::fk::ControlOutput law{};
  gnc::Vec3 force_eci = gnc::Vec3::Zero();
  gnc::Vec3 torque_body = gnc::Vec3::Zero();
  gnc::Vec3 force_body_for_allocation = gnc::Vec3::Zero();  // force in the held body frame
};

class GncCycle {
 public:
  void init(const GncConfig& config);

  // Validates and stores a packet for the next step(). Returns the verdict (counted).
  io::SensorCheck offer_sensor(const formation_sensor_t& m);
  // One control rate-group run for this tick. Uses the packet offered since the last run, if
  // any; otherwise (once packets have started) counts a stale tick and goes SAFE after
  // stale_limit consecutive ones.
  void step(std::uint64_t tick, CycleOutput* out);

  ModeManager& modes() { return modes_; }
  const ModeManager& modes() const { return modes_; }
  const GncCounters& counters() const { return counters_; }
  const GncConfig& config() const { return config_; }

 private:
  void compute_keep(const formation_sensor_t& m, CycleOutput* out);

  GncConfig config_{};
  ModeManager modes_{};
  GncCounters counters_{};
  formation_sensor_t pending_{};
  bool have_pending_ = false;
  std::int64_t last_step_ = -1;
  std::uint32_t stale_run_ = 0;
  std::uint32_t failure_run_ = 0;
  gnc::Vec3 last_force_eci_ = gnc::Vec3::Zero();
  gnc::Vec4 last_accel_u_ = gnc::Vec4::Zero();
};

}  // namespace fsw::executive
