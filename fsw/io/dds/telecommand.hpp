// Telecommands from the ground: decoding the DDS wire sample and the validator (the one
// implementation, used by the executive and the ground console). The data types and names are
// fsw/interfaces/telecommand.hpp, also reachable here. Pure functions on fixed-size data: no
// heap, no exceptions. A command the validator rejects must change nothing.
#pragma once

#include "interfaces/modes.hpp"
#include "interfaces/telecommand.hpp"

extern "C" {
#include "formation_ground.h"
}

namespace fsw::io::dds {

using Mode = interfaces::Mode;

using interfaces::CommandKind;
using interfaces::CommandLimits;
using interfaces::FlightState;
using interfaces::kNumArgs;
using interfaces::RejectReason;
using interfaces::Stage;
using interfaces::Telecommand;
using interfaces::Verdict;
using interfaces::to_string;

Verdict validate_telecommand(const Telecommand& cmd, const FlightState& state,
                             const CommandLimits& limits = CommandLimits{}) noexcept;

// Wire sample -> decoded command (key id and sequence number included; the MAC stays in the
// wire sample for the authenticator). Checks the kind and that the origin string is terminated;
// ranges are the validator's job. Returns kNone on success (then *out is written).
RejectReason decode_telecommand(const formation_ground_Telecommand& wire, Telecommand* out) noexcept;

}  // namespace fsw::io::dds
