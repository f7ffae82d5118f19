// Glue between the flight executive (fsw/executive) and the DDS bridge, so that wiring the
// ground link into the executive is a few lines (docs/ground.md, "Integration"). Everything
// here runs on the control thread: no heap, no locks, no blocking, bounded loops.
#pragma once

#include <cstdint>

#include "executive/gnc_cycle.hpp"
#include "executive/ground_port.hpp"
#include "executive/modes.hpp"
#include "executive/rate_groups.hpp"
#include "io/dds/dds_bridge.hpp"

namespace fsw::io::dds {

// Health counters the executive keeps outside the GNC cycle.
struct ExecutiveHealth {
  std::uint32_t can_tx_errors = 0;
  std::uint32_t rx_errors = 0;
  std::uint32_t commands_accepted = 0;
  std::uint32_t commands_rejected = 0;
};

// One telemetry sample from a completed GNC cycle (call after GncCycle::step when
// out.command_ready). The gnc rate group is group 0 of the scheduler.
void fill_telemetry(const executive::CycleOutput& out, const executive::GncCycle& gnc,
                    const executive::RateGroupScheduler& scheduler, const ExecutiveHealth& health,
                    TelemetrySample* sample) noexcept;

// Setters for the parameters a telecommand may change. A null entry means the executive cannot
// change that parameter; such commands are rejected as "not available" (and change nothing).
// Each setter returns false if it could not apply the value (the command then FAILS).
struct ParameterHooks {
  void* context = nullptr;
  bool (*set_rho0)(void* context, double rho0_m) = nullptr;
  bool (*set_gains)(void* context, double alpha, double beta) = nullptr;
  bool (*set_target)(void* context, double x, double y, double z) = nullptr;
  bool (*start_reconfig)(void* context, double size_m, double duration_s) = nullptr;
};

// Takes at most max_commands telecommands from the bridge, validates each against the current
// mode, answers ACCEPTED/REJECTED, applies it (mode requests go to the ModeManager, parameters
// to the hooks) and answers EXECUTED/FAILED. Returns the number handled.
int service_telecommands(DdsBridge* bridge, executive::ModeManager* modes, const ParameterHooks& hooks,
                         std::uint64_t cycle, ExecutiveHealth* health, int max_commands = 4) noexcept;

// Publishes one mode event (from ModeManager::pop_event) as a DDS event.
bool push_mode_event(DdsBridge* bridge, const executive::ModeEvent& e, double t) noexcept;

// Parameter hooks onto a GncCycle's setters: rho0, the Baumgarte gains and the pointing-target
// offset. start_reconfig stays null (rejected "not available") unless the cycle can re-plan.
ParameterHooks gnc_parameter_hooks(executive::GncCycle* gnc) noexcept;

// The executive's ground port over the DDS bridge (fsw --ground).
class DdsGroundPort final : public executive::GroundPort {
 public:
  explicit DdsGroundPort(DdsBridge* bridge) : bridge_(bridge) {}
  void service_commands(executive::GncCycle* gnc, std::uint64_t tick) noexcept override;
  void publish_telemetry(const executive::CycleOutput& out, const executive::GncCycle& gnc,
                         const executive::RateGroupScheduler& scheduler,
                         const executive::ExecutiveCounters& counters) noexcept override;
  void publish_mode_event(const executive::ModeEvent& e, double t) noexcept override;

  const ExecutiveHealth& health() const noexcept { return health_; }

 private:
  DdsBridge* bridge_;
  ExecutiveHealth health_{};
  TelemetrySample sample_{};  // scratch: 400 bytes kept off the control thread's stack
  double last_t_ = 0.0;  // mission time of the last telemetry sample (stamps parameter events)
};

}  // namespace fsw::io::dds
