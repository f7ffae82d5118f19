// The executive's ground port (interfaces/ground_port.hpp) over the DDS bridge (fsw --ground):
// telemetry samples to the wire type, events, telecommands and their verification stages.
// Knows nothing of the executive. Everything here runs on the control thread: no heap, no
// locks, no blocking, bounded loops.
#pragma once

#include "interfaces/ground_port.hpp"
#include "io/dds/dds_bridge.hpp"

namespace fsw::io::dds {

// The port's sample in the wire type (the bridge fills spacecraft_id, seq, stamp_ns and
// telemetry_dropped).
void to_wire(const interfaces::TelemetrySample& s, TelemetrySample* wire) noexcept;

class DdsGroundPort final : public interfaces::GroundPort {
 public:
  explicit DdsGroundPort(DdsBridge* bridge) : bridge_(bridge) {}
  bool publish_telemetry(const interfaces::TelemetrySample& sample) noexcept override;
  bool publish_event(const interfaces::GroundEvent& event) noexcept override;
  bool poll_telecommand(interfaces::Telecommand* out) noexcept override;
  bool acknowledge(const interfaces::Telecommand& cmd, const interfaces::CommandOutcome& outcome) noexcept override;
  // queue full, malformed, refused by the authenticator, RETIRE_KEY refused
  std::uint64_t telecommands_rejected_at_port() const noexcept override;

 private:
  DdsBridge* bridge_;
  TelemetrySample wire_{};  // scratch: 400 bytes kept off the control thread's stack
};

}  // namespace fsw::io::dds
