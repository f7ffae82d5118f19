// What one GNC cycle produces: the command set for the bus and the telemetry of the law that
// computed it, and the counters the cycle keeps (every rejection and failure is counted).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "io/can_codec.hpp"
#include "io/message_validation.hpp"

namespace fsw::executive {

struct ReconfigTelemetry {
  double t = 0.0;
  bool active = false;           // the law ran this cycle (t in [t0, tf))
  double psi = 0.0;              // rad, measured
  double psi_dot = 0.0;          // rad/s, measured
  gnc::reconfiguration::StepOutput law{};
  double f1 = 0.0, f2 = 0.0;     // N, commanded
};

struct PdTelemetry {
  bool active = false;                       // the add-on ran this cycle
  gnc::Vec3 error = gnc::Vec3::Zero();       // X_ref - X at the packet's t, m (ECI)
  gnc::Vec3 error_rate = gnc::Vec3::Zero();  // Xd_ref - Xd, m/s
  gnc::Vec3 force_eci = gnc::Vec3::Zero();   // K_D e' + K_P e, N
};

struct GncCounters {
  std::uint32_t sensor_accepted = 0;
  std::array<std::uint32_t, static_cast<std::size_t>(io::SensorCheck::kCount)> sensor_rejected{};
  std::uint32_t stale_ticks = 0;            // ticks without a valid packet (once started)
  std::uint32_t sensor_resyncs = 0;         // step window moved by agreeing jump packets
  std::uint32_t zero_holds = 0;             // all-off command sets sent without a packet
  std::uint32_t gnc_failures = 0;
  std::uint32_t saturations = 0;
  std::uint32_t encode_failures = 0;
  std::uint32_t reconfig_steps = 0;           // RECONFIG cycles that ran the law
  std::uint32_t reconfig_negative = 0;        // Eq. (35) asked for a negative thrust (clipped)
  std::uint32_t reconfig_torque_limited = 0;  // start-up clamp active
  std::uint32_t pd_resets = 0;                // PD reference (re)set from the measured state
  std::uint32_t replans = 0;                  // reconfigurations planned by telecommand
  std::uint32_t replan_failures = 0;          // ... that could not be planned (command FAILED)
  std::uint32_t sensor_rejected_total() const {
    std::uint32_t n = 0;
    for (auto v : sensor_rejected) n += v;
    return n;
  }
};

struct CycleOutput {
  bool command_ready = false;   // a command set for step `step` is in `frames`
  std::int64_t step = -1;
  double t = 0.0;
  io::ThrusterCommand command{};
  std::array<io::CanFrame, interfaces::can::kThrCmdFrames> frames{};
  gnc::fk::ControlOutput law{};
  gnc::Vec3 force_eci = gnc::Vec3::Zero();
  gnc::Vec3 torque_body = gnc::Vec3::Zero();
  gnc::Vec3 force_body_for_allocation = gnc::Vec3::Zero();  // force in the held body frame
  ReconfigTelemetry reconfig{};
  PdTelemetry pd{};
};

}  // namespace fsw::executive
