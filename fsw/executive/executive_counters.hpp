// Counters the executive keeps outside the GNC cycle (I/O failures, telecommands, ticks).
#pragma once

#include <cstdint>

namespace fsw::executive {

struct ExecutiveCounters {
  std::uint32_t can_tx_errors = 0;
  std::uint32_t status_tx_errors = 0;
  std::uint32_t rx_errors = 0;        // LCM decode errors/overflows on our inboxes
  std::uint32_t commands_accepted = 0;  // ground telecommands
  std::uint32_t commands_rejected = 0;     // by the executive (validation, mode, execution)
  std::uint32_t commands_rejected_at_port = 0;  // by the ground port (queue full, malformed)
  // Every rejected telecommand, wherever it was rejected (telemetry and the final line).
  std::uint32_t commands_rejected_total() const { return commands_rejected + commands_rejected_at_port; }
  std::uint64_t ticks = 0;
};

}  // namespace fsw::executive
