// The control rate group's work: validate the sensor packet (and convert it, once, to a
// gnc::Measurement), detect stale data, dispatch to the active mode's law (executive/modes/),
// apply the fault responses, and actuate (allocation + THR_CMD frames, executive/actuation.hpp).
// Sending the frames is the Executive's. No heap, no exceptions; every rejection and failure is
// counted. The laws are members, dispatched through a fixed table indexed by the mode code.
#pragma once

#include <array>
#include <cstdint>

#include "executive/cycle_output.hpp"
#include "executive/gnc_config.hpp"
#include "executive/modes.hpp"
#include "executive/modes/keep_mode.hpp"
#include "executive/modes/mode_law.hpp"
#include "executive/modes/reconfig_mode.hpp"
#include "executive/modes/zero_thrust_mode.hpp"
#include "gnc/common/measurement.hpp"
#include "io/message_validation.hpp"

namespace fsw::executive {

class GncCycle {
 public:
  GncCycle() = default;
  GncCycle(const GncCycle&) = delete;  // the dispatch table points into this object
  GncCycle& operator=(const GncCycle&) = delete;

  // Returns false if a configured reconfiguration plan cannot be computed.
  bool init(const GncConfig& config);

  // Validates and stores a packet for the next step(), offered at now_ns (CLOCK_MONOTONIC, the
  // executive's clock: a step past the next one is judged by how long the stream has been
  // silent). Returns the verdict (counted).
  io::SensorCheck offer_sensor(const formation_sensor_t& m, std::int64_t now_ns);
  // One control rate-group run for this tick at now_ns (CLOCK_MONOTONIC, the executive's clock).
  // Uses the packet offered since the last run, if any; otherwise (once packets have started)
  // counts a stale tick, and goes SAFE once stale_limit base periods of time have passed since
  // the last valid packet (time, not ticks: rejected datagrams neither reset nor advance it).
  void step(std::uint64_t tick, std::int64_t now_ns, CycleOutput* out);
  // The same with the tick as the clock (tick * base period): for tests without a wall clock.
  void step(std::uint64_t tick, CycleOutput* out) {
    step(tick, static_cast<std::int64_t>(tick) * config_.base_period_ns, out);
  }
  // A tick that no packet drove: if the mode commands zero thrust (BOOT, STANDBY, SAFE) and
  // packets have started, fills *frames with a complete all-off THR_CMD set (seq of the last
  // accepted step, counted in zero_holds) and returns true, so that the thruster drive is never
  // left without a command in SAFE. false: nothing to send.
  bool zero_thrust_hold(std::array<io::CanFrame, interfaces::can::kThrCmdFrames>* frames);

  // Telecommanded parameters (control thread only). Ranges are the telecommand validator's job;
  // these refuse only values the law cannot use (non-finite, non-positive). The law's rho0 and
  // target offset move to the commanded values along SmoothProfiles while KEEP runs.
  bool set_rho0(double rho0_m);
  bool set_gains(double alpha, double beta);
  // Pointing target = the leader's centre + offset (ECI, m; Section V points at the centre).
  bool set_target_offset(const gnc::Vec3& offset_eci);
  // Plans a reconfiguration to a relative orbit of size_m lasting about duration_s from the
  // latest accepted packet (gnc/reconfiguration/replan.hpp) and enters RECONFIG; the thrusters
  // stay off until the planned start. Only with a reconfiguration vehicle configured, from
  // STANDBY or KEEP. Returns false (nothing changed) if no plan exists.
  bool start_reconfig(double size_m, double duration_s);
  double plan_epoch() const { return reconfig_.plan_epoch(); }  // mission time of the plan clock's zero

  double rho0_commanded() const { return keep_.rho0_commanded(); }
  bool rho0_changing() const { return keep_.rho0_changing(); }
  const gnc::Vec3& target_offset_commanded() const { return keep_.target_offset_commanded(); }

  ModeManager& modes() { return modes_; }
  const ModeManager& modes() const { return modes_; }
  const GncCounters& counters() const { return counters_; }
  const GncConfig& config() const { return config_; }
  const gnc::reconfiguration::MinEnergyPlan& reconfig_plan() const { return reconfig_.plan(); }

 private:
  void respond(LawOutcome outcome, std::int64_t step);  // the fault responses
  bool stale_tick(std::uint64_t tick, std::int64_t now_ns);  // false: no packet to run on
  io::SensorCheck judge_sequence(const formation_sensor_t& m, std::int64_t now_ns, io::SensorCheck c);
  bool resync(const formation_sensor_t& m);                  // true: a re-synchronising packet

  // A step past the next one is believed only after this many base periods without an accepted
  // packet: one period is the longest a live plant at the control rate leaves between packets.
  static constexpr std::int64_t kJumpSilencePeriods = 1;

  GncConfig config_{};
  ModeManager modes_{};
  GncCounters counters_{};
  gnc::Measurement pending_{};
  bool have_pending_ = false;
  std::int64_t last_step_ = -1;
  std::int64_t last_valid_ns_ = 0;  // when the last valid packet was taken by a cycle
  std::int64_t last_accept_ns_ = 0;  // when the last packet was accepted (offer_sensor's clock)
  std::int64_t resync_step_ = -1;   // last packet of the current run of step jumps
  std::uint32_t resync_run_ = 0;    // consecutive step-jump packets that agree with each other
  std::uint32_t failure_run_ = 0;
  ZeroThrustMode zero_thrust_{};
  KeepMode keep_{};
  ReconfigMode reconfig_{};
  std::array<ModeLaw*, interfaces::kModeCount> laws_{};  // by mode code
  std::size_t last_law_ = interfaces::kModeCount;        // law of the previous cycle (none yet)
};

}  // namespace fsw::executive
