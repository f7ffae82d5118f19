// BOOT, STANDBY and SAFE: no law runs; every thruster is commanded off (a complete command set
// of zeros still goes out every cycle).
#pragma once

#include "executive/modes/mode_law.hpp"

namespace fsw::executive {

class ZeroThrustMode final : public ModeLaw {
 public:
  LawOutcome step(const gnc::Measurement&, CycleOutput&, GncCounters&, ModeCommand& cmd) noexcept override {
    cmd.actuation = Actuation::kZero;
    return LawOutcome::kIdle;
  }
};

}  // namespace fsw::executive
