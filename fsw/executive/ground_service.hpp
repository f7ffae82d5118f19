// The executive's side of the ground link (interfaces/ground_port.hpp): it handles the
// telecommands (validated against the mode table and the current mode, applied, each executed
// parameter change or re-plan raised as an event where it happens), fills the telemetry sample
// and words the mode events. Control thread only: no heap, bounded loops, never blocks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "executive/cycle_output.hpp"
#include "executive/executive_counters.hpp"
#include "executive/gnc_cycle.hpp"
#include "executive/modes.hpp"
#include "executive/rate_groups.hpp"
#include "interfaces/ground_port.hpp"

namespace fsw::executive {

// Which telecommands this executive carries out; one that is valid but not available is
// rejected "not available" and changes nothing.
struct CommandAvailability {
  std::array<bool, static_cast<std::size_t>(interfaces::CommandKind::kCount)> kind{};
  // Every command; START_RECONFIG (and the RECONFIG mode) only with a reconfiguration vehicle.
  static CommandAvailability for_cycle(const GncCycle& gnc) noexcept;
  bool has(interfaces::CommandKind k) const noexcept {
    return static_cast<std::size_t>(k) < kind.size() && kind[static_cast<std::size_t>(k)];
  }
  void set(interfaces::CommandKind k, bool available) noexcept {
    if (static_cast<std::size_t>(k) < kind.size()) {
      kind[static_cast<std::size_t>(k)] = available;
    }
  }
};

// Takes at most max_commands telecommands from the port; answers each ACCEPTED or REJECTED,
// applies it (mode requests to the ModeManager, parameters to the GNC cycle) and answers
// EXECUTED or FAILED. t: mission time of the latest cycle (stamps the events). Counts into
// counters->commands_accepted/rejected. Returns the number handled.
int service_telecommands(interfaces::GroundPort* port, GncCycle* gnc, const CommandAvailability& available,
                         std::uint64_t cycle, double t, ExecutiveCounters* counters, int max_commands = 4) noexcept;

// One telemetry sample from a completed GNC cycle (out.command_ready). The gnc rate group is
// group 0 of the scheduler.
void fill_telemetry(const CycleOutput& out, const GncCycle& gnc, const RateGroupScheduler& scheduler,
                    const ExecutiveCounters& counters, interfaces::TelemetrySample* sample) noexcept;

// One mode event (from ModeManager::pop_event) as a ground event.
bool publish_mode_event(interfaces::GroundPort* port, const ModeEvent& e, double t) noexcept;

}  // namespace fsw::executive
