// The scripted commands of ground-console: --at "SECONDS COMMAND" (seconds after the first
// telemetry sample) and --at-t "T COMMAND" (once the telemetry's mission time reaches T). Every
// value is checked at start-up, before any DDS participant exists: a time that is not a finite
// number inside its range, a missing command or a line longer than kMaxScriptLineBytes stops
// the console with a message naming the option and the value (docs/ground.md).
#pragma once

#include <cstddef>
#include <string>

namespace ground {

// --duration's maximum, and so the latest --at: a session runs at most 30 days.
inline constexpr double kMaxSessionS = 30.0 * 86400.0;
// The longest --at / --at-t value: a console command is a verb and a few numbers; 1 KiB is far
// more than any, and a longer value is a mistake (or a flood), not a command.
inline constexpr std::size_t kMaxScriptLineBytes = 1024;

struct ScriptAction {
  double at_s = 0.0;
  std::string line;           // the command, as typed at the console's prompt
  bool mission_time = false;  // at_s is the flight's mission time t, not seconds since the first sample
  bool done = false;
};

// Parses the value of --at (mission_time false) or --at-t (true). The time is a decimal number
// in [0, kMaxSessionS] for --at, [0, fsw::config::kMaxManoeuvreTimeS] for --at-t (the mission
// times a scenario can reach); NaN, inf, negatives, trailing junk ("5s") are refused. On failure
// returns false with "--at '<value>': <why> (...)" in *error (the value cut to 60 characters).
bool parse_script_action(const std::string& value, bool mission_time, ScriptAction* out, std::string* error);

}  // namespace ground
