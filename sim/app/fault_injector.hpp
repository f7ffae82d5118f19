// One follower's [[faults]] (fsw/config/fault_table.hpp) as the lockstep runner applies them,
// deterministically (nothing random) and to that follower alone: its own thrusters, its own
// sensor packets, its own noise stream untouched (a dropped packet still draws its noise, so the
// stream after the window is the one a fault-free run has).
// A fault acts on the step whose time t (the packet's, t = step dt) has start <= t < end:
//   thruster_stuck_off / _on: the step's thrust of `slot` is forced (Plant, ThrusterOverrides)
//     to 0 / level x max_thrust whatever the command (its scale error does not apply: the
//     stuck thrust is what it delivers);
//   sensor_dropout: the step's packet is not sent (no command set is then due: the step is not
//     a miss, the thrusters are off, and the lockstep step takes at least dt of wall time, so
//     that the fsw's stale-data limit, counted in its own wall-clock ticks, sees the gap);
//   sensor_bias: the packet's position is that of the point b = position_m away in the leader's
//     Hill frame (Eq. 16): X' = X + R^T b, and its velocity that point's, Xd' = Xd + R'^T b, so
//     that the relative state the fsw computes is the truth's shifted by the constant b.
// Each fault's activation and end is a line on the sim's log (stderr) and an entry of the
// follower's "faults" list in the run summary.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <vector>

#include "config/fault_table.hpp"
#include "plant/plant.hpp"

namespace fsw::sim {

class FollowerFaults {
 public:
  FollowerFaults() = default;
  // The entries of `all` for follower `id`; max_thrust: [thrusters].max_thrust, N.
  FollowerFaults(int id, const std::vector<config::FaultEntry>& all, double max_thrust);

  // Sets the faults active at step time t; activations and ends are written to `log` (null: none).
  void begin_step(double t, std::FILE* log);
  // The run ended at time t: a fault still active ends there.
  void finish(double t, std::FILE* log);

  bool packet_dropped() const { return dropped_; }
  void count_dropped();
  // The active bias applied to a packet's ECI position and velocity (leader at r_L, v_L).
  void bias(const gnc::Vec3& leader_r, const gnc::Vec3& leader_v, gnc::Vec3* X, gnc::Vec3* Xd) const;
  const ThrusterOverrides& stuck() const { return stuck_; }
  // The step's impulses of the stuck thrusters.
  void account(const StepUse& use);

  bool empty() const { return faults_.empty(); }
  // The "faults" list of the summary: one entry per fault, in file order.
  nlohmann::json json() const;

 private:
  struct Fault {
    config::FaultEntry entry;
    bool on = false;
    bool ever = false;
    double from_s = 0.0, to_s = 0.0;  // the first active step's time, the first inactive one's
    double delivered_N_s = 0.0;       // thruster faults: what the slot delivered while stuck
    double as_commanded_N_s = 0.0;    // what it would have delivered as commanded
    std::int64_t packets_dropped = 0;
  };
  void event(const Fault& f, bool on, double t, std::FILE* log) const;

  int id_ = 0;
  double max_thrust_ = 0.0;
  std::vector<Fault> faults_;
  bool dropped_ = false;
  gnc::Vec3 bias_ = gnc::Vec3::Zero();
  ThrusterOverrides stuck_{};
};

}  // namespace fsw::sim
