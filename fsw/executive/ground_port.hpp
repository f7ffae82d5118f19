// The executive's port to the ground link (F Prime style: the executive calls a port, an
// adapter in io/ implements it). The executive knows nothing of DDS; fsw/io/dds/executive_link
// implements this port over the DDS bridge, tests can implement it in memory.
// Every call is made on the control thread and must be bounded, allocation-free and
// non-blocking.
#pragma once

#include <cstdint>

#include "executive/executive_counters.hpp"
#include "executive/gnc_cycle.hpp"
#include "executive/modes.hpp"
#include "executive/rate_groups.hpp"

namespace fsw::executive {

class GroundPort {
 public:
  // Once per tick, before the rate groups: take, validate, answer and apply the telecommands
  // that arrived (mode requests to gnc->modes(), parameters to gnc's setters).
  virtual void service_commands(GncCycle* gnc, std::uint64_t tick) noexcept = 0;
  // After a GNC cycle that produced a command set: one telemetry sample.
  virtual void publish_telemetry(const CycleOutput& out, const GncCycle& gnc, const RateGroupScheduler& scheduler,
                                 const ExecutiveCounters& counters) noexcept = 0;
  // For each mode event taken from the mode manager's log; t is the mission time of the cycle.
  virtual void publish_mode_event(const ModeEvent& e, double t) noexcept = 0;

 protected:
  GroundPort() = default;
  ~GroundPort() = default;
  GroundPort(const GroundPort&) = default;
  GroundPort& operator=(const GroundPort&) = default;
};

}  // namespace fsw::executive
