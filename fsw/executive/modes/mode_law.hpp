// One flight mode's control law behind one small interface. The GNC cycle keeps validation,
// staleness, the fault responses, mode dispatch and actuation; a law only turns a measurement
// into a ModeCommand (and its telemetry). A new mode or a second vehicle type is one new
// ModeLaw, registered in GncCycle's dispatch table (indexed by the mode code of
// interfaces/modes.hpp). Laws are members of the cycle: nothing is allocated.
#pragma once

#include <array>
#include <cstdint>

#include "executive/cycle_output.hpp"
#include "gnc/common/measurement.hpp"
#include "interfaces/thruster_layout.hpp"

namespace fsw::executive {

// What the actuation step is to do with a law's command.
enum class Actuation : std::uint8_t {
  kZero = 0,  // all thrusters off
  kAllocate,  // allocate force_body/torque_body to the 12 thrusters (up to GncConfig::max_thrust)
  kDirect,    // thrust_n as given (the law chose the thrusters and their limits)
};

struct ModeCommand {
  Actuation actuation = Actuation::kZero;
  gnc::Vec3 force_body = gnc::Vec3::Zero();   // N, in the held body frame (kAllocate)
  gnc::Vec3 torque_body = gnc::Vec3::Zero();  // N m (kAllocate)
  std::array<double, interfaces::kNumThrusters> thrust_n{};  // N (kDirect)
};

// How the cycle went, for the executive's fault responses.
enum class LawOutcome : std::uint8_t {
  kIdle = 0,  // nothing to control (zero-thrust modes): the failure run is left as it is
  kOk,        // the law ran (or holds by plan): the failure run ends
  kFailed,    // the law could not produce a command: counted, SAFE after failure_limit in a row
  kComplete,  // the manoeuvre is over: back to STANDBY
};

class ModeLaw {
 public:
  // Called on the first cycle in this law after a cycle in another one (and on the first cycle).
  virtual void enter() noexcept {}
  // One control step at measurement m: fills cmd and the law's telemetry in out (cleared by the
  // caller), counts into counters.
  virtual LawOutcome step(const gnc::Measurement& m, CycleOutput& out, GncCounters& counters,
                          ModeCommand& cmd) noexcept = 0;

 protected:
  ModeLaw() = default;
  ~ModeLaw() = default;
  ModeLaw(const ModeLaw&) = default;
  ModeLaw& operator=(const ModeLaw&) = default;
};

}  // namespace fsw::executive
