// The lockstep loop of the sim, over one SilPlant: per step k, publish the sensor packet (truth
// plus optional noise), wait (bounded) for the command set of step k and the fsw status that
// closes it, log them in canonical order, then advance the plant holding the command (zero
// thrust after a miss; the fsw is declared lost after max_missed misses in a row). With
// realtime > 0 the loop is free-running at that multiple of real time instead.
#pragma once

#include <csignal>
#include <cstdint>
#include <random>
#include <vector>

#include "app/lcm_log_writer.hpp"
#include "io/can_codec.hpp"
#include "io/can_transport.hpp"
#include "io/lcm_bus.hpp"
#include "plant/sil_plant.hpp"

extern "C" {
#include "formation_can_frame_t.h"
#include "formation_fsw_status_t.h"
#include "formation_sensor_t.h"
}

namespace fsw::sim {

struct SensorNoise {  // 1 sigma, per axis
  bool enabled = false;
  std::uint64_t seed = 1;
  double position = 0.0, velocity = 0.0, attitude = 0.0, rate = 0.0;
};

struct LockstepSettings {
  double dt = 0.0;            // s, step
  std::int64_t k0 = 0;        // step number of the first packet (t = k0 dt)
  std::int64_t n_steps = 0;   // steps advanced; packet n_steps is the last (flagged)
  double realtime = 0.0;      // 0: lockstep, else free-running at this multiple of real time
  int step_timeout_ms = 2000;
  int max_missed = 20;
  bool quiet = false;
  SensorNoise noise{};
};

// What the run did (the summary and timing reports are written from it).
struct RunRecord {
  std::int64_t steps_done = 0;
  std::int64_t missed = 0, late_sets = 0, heartbeats = 0, limited_steps = 0;
  double delta_v = 0.0, energy = 0.0, impulse = 0.0;
  bool fsw_lost = false, interrupted = false;
  double wall_s = 0.0;
  std::uint32_t frames_rejected = 0;
  bool have_status = false;
  formation_fsw_status_t last_status{};
  std::vector<double> latency_us;    // packet published -> command set complete
  std::vector<double> fsw_cycle_us;  // the fsw's own tick time, from its status (compute_ns)
};

struct SilLinks {
  io::LcmBus* in = nullptr;        // fsw status (and the CAN frames over LCM)
  io::LcmBus* out = nullptr;       // sensor packets
  io::CanTransport* can = nullptr;
  bool socketcan = false;          // the LCM bus is then polled separately
};

class LockstepRunner {
 public:
  LockstepRunner(const LockstepSettings& settings, SilPlant& plant, const SilLinks& links, LcmLogWriter& log);

  bool subscribe_status();
  // Before step 0: true once the fsw's heartbeat is on the bus (bounded by seconds).
  bool wait_for_fsw(double seconds, const volatile std::sig_atomic_t& stop);
  // The run, until the last packet, a lost fsw or `stop`.
  RunRecord run(const volatile std::sig_atomic_t& stop);

 private:
  using Clock = std::chrono::steady_clock;
  formation_sensor_t sensor_packet(std::int64_t k);
  void drain_status();
  bool wait_for_command(const formation_sensor_t& m, Clock::time_point t_pub, Clock::time_point deadline,
                        Thrusts* thrust, const volatile std::sig_atomic_t& stop);
  void take_frame(const io::CanFrame& f, const formation_sensor_t& m, Clock::time_point t_pub, bool* complete,
                  Thrusts* thrust);
  void flush_step_log(double t);
  bool count_miss(bool complete, std::int64_t k);
  void account(const StepUse& use);
  void progress(std::int64_t k, double t, Clock::time_point wall0, int* last_pct) const;
  gnc::Vec3 gauss3(double sigma);

  LockstepSettings s_;
  SilPlant& plant_;
  SilLinks links_;
  LcmLogWriter& log_;
  io::LcmInbox<formation_fsw_status_t, 16> status_in_;
  io::LcmOutbox<formation_sensor_t> sensor_out_;
  io::ThrusterCommandAssembler assembler_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::int64_t consecutive_missed_ = 0;
  RunRecord r_;
  // Log order per step is canonical -- SIL_SENSOR k, the command frames of step k, FSW_STATUS k --
  // whatever the arrival interleaving, so that a lockstep run's log is reproducible bit for bit.
  std::vector<formation_can_frame_t> step_frames_;
  std::vector<formation_fsw_status_t> step_status_;
};

}  // namespace fsw::sim
