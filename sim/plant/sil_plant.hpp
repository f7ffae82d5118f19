// The plant as the lockstep runner (sim/app/lockstep_runner.hpp) sees it, whichever vehicle it
// is: the formation-keeping follower of Cho & Udwadia 2013 (FormationKeepingSilPlant, over
// Plant) or the two-thruster reconfiguration vehicle of Yoshimura 2018 (ReconfigSilPlant, over
// ReconfigPlant). Besides the dynamics, each keeps its own truth record and writes its own
// progress line, summary block and closing lines.
#pragma once

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <cstdio>

#include "interfaces/thruster_layout.hpp"
#include "plant/plant.hpp"

extern "C" {
#include "formation_fsw_status_t.h"
}

namespace fsw::sim {

using Thrusts = std::array<double, interfaces::kNumThrusters>;

// What the closing lines quote besides the plant's own record.
struct RunFigures {
  double latency_p50_us = 0.0;
  double latency_p99_us = 0.0;
  double delta_v = 0.0;  // m/s
};

class SilPlant {
 public:
  virtual ~SilPlant() = default;

  // Truth state in ECI: what the sensor packet of the current step is made from.
  virtual PlantState eci_state() const = 0;
  // Truth record of the state the command of step k (0..n_steps) will act on.
  virtual void record_truth(std::int64_t k, std::int64_t n_steps) = 0;
  // A status of the fsw, as received (before the log zeroes its wall-clock fields).
  virtual void record_status(const formation_fsw_status_t& status) = 0;
  // Advances by dt holding the bus thrusts; `commanded`: they are this step's command set
  // (false: zero thrust after a missed step); `stuck`: the thrusters a fault forces (none is
  // forced on a plant without a thruster fault model: the scenario refuses such faults there).
  virtual StepUse advance(double dt, const Thrusts& thrust, bool commanded, const ThrusterOverrides& stuck) = 0;

  // Simulated time since the run started, s.
  virtual double elapsed() const = 0;
  // The orbital period the run length is measured in, s.
  virtual double period() const = 0;

  // "sim: [ pct%] t=... " at the packet time t.
  virtual void print_progress(std::FILE* out, int pct, double t, std::int64_t missed, double wall_s) const = 0;
  // The plant's block of the summary JSON ("errors" or "reconfiguration").
  virtual void add_summary(nlohmann::json& summary) const = 0;
  // The closing lines after "sim: done: ...".
  virtual void print_summary(std::FILE* out, const RunFigures& run) const = 0;
};

}  // namespace fsw::sim
