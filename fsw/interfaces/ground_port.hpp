// The flight executive's port to the ground link (F Prime style: the executive calls a port,
// an adapter implements it: fsw/io/dds/executive_link over the DDS bridge, tests in memory).
// Data types only, plus the abstract port. Every call is made on the control thread and must be
// bounded, allocation-free and non-blocking; a full queue drops (and counts) rather than waits.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "interfaces/can_bus.hpp"
#include "interfaces/telecommand.hpp"

namespace fsw::interfaces {

// One telemetry sample of a control cycle (the link adds its own sequence number and stamp).
struct TelemetrySample {
  std::int64_t step = 0;              // control step
  double t = 0.0;                     // mission time, s
  std::uint8_t mode = 0;              // Mode code
  std::uint8_t gnc_status = 0;        // fsw::gnc::Status
  double e1 = 0.0, e2 = 0.0, e3_deg = 0.0, e4 = 0.0;  // constraint errors (KEEP) / RECONFIG diagnostics
  std::array<double, 3> force_eci{};     // N
  std::array<double, 3> torque_body{};   // N m
  std::array<double, 3> separation{};    // separation-principle diagnostic
  std::int32_t separation_rank = 0;
  std::array<double, can::kNumThrusters> thrust_n{};  // commanded, N
  double rho0 = 0.0;                  // m, radius in use
  double alpha = 0.0, beta = 0.0;     // Baumgarte gains in use (all rows)
  std::uint32_t sensor_accepted = 0, sensor_rejected = 0, stale_ticks = 0, gnc_failures = 0;
  std::uint32_t saturations = 0, can_tx_errors = 0, rx_errors = 0, mode_changes = 0;
  std::uint64_t overruns = 0, slips = 0;
  std::int64_t cycle_last_ns = 0, cycle_max_ns = 0;  // GNC rate group's execution time
  std::uint32_t commands_accepted = 0, commands_rejected = 0;
};

enum class Severity : std::uint8_t { kDebug = 0, kInfo, kWarning, kError, kCritical };

inline constexpr std::size_t kEventTextSize = 120;  // including the terminating NUL

struct GroundEvent {
  Severity severity = Severity::kInfo;
  double t = 0.0;  // mission time, s
  std::array<char, kEventTextSize> text{};
};

// A verification stage for a telecommand (ACCEPTED/REJECTED, then EXECUTED/FAILED).
struct CommandOutcome {
  Stage stage = Stage::kAccepted;
  RejectReason reason = RejectReason::kNone;
};

class GroundPort {
 public:
  // Each returns false if the item could not be queued (counted by the implementation).
  virtual bool publish_telemetry(const TelemetrySample& sample) noexcept = 0;
  virtual bool publish_event(const GroundEvent& event) noexcept = 0;
  // The next decoded telecommand, if any (false: none waiting).
  virtual bool poll_telecommand(Telecommand* out) noexcept = 0;
  virtual bool acknowledge(const Telecommand& cmd, const CommandOutcome& outcome) noexcept = 0;
  // Telecommands the port itself rejected before the executive saw them (queue full,
  // malformed); part of the telemetry's commands_rejected.
  virtual std::uint64_t telecommands_rejected_at_port() const noexcept { return 0; }

 protected:
  GroundPort() = default;
  ~GroundPort() = default;
  GroundPort(const GroundPort&) = default;
  GroundPort& operator=(const GroundPort&) = default;
};

}  // namespace fsw::interfaces
