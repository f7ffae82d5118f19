// The GNC cycle's actuation step: a mode law's command becomes the thruster command set and its
// THR_CMD frames (allocation to the 12 thrusters for a body wrench, the law's own thrusts for a
// direct command). Sending the frames is the Executive's I/O.
#pragma once

#include <cstdint>

#include "executive/cycle_output.hpp"
#include "executive/modes.hpp"
#include "executive/modes/mode_law.hpp"

namespace fsw::executive {

// Fills out->command and out->frames for `step` in `mode`; counts saturations and encode
// failures (a command that cannot be encoded goes out as all thrusters off).
void actuate(const ModeCommand& cmd, Mode mode, std::int64_t step, double max_thrust, CycleOutput* out,
             GncCounters* counters);

}  // namespace fsw::executive
