// The fleet the operator expects (--fleet): the spacecraft ids the console follows. With it, a
// sample, event or ack from any other id is refused and counted (Console::not_in_fleet) and
// never takes one of the kMaxFollowers rows, so a forger writing ids nobody flies cannot push
// the real followers out of the fleet view nor make @all wait for them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ground {

// Ids 1..999 and ranges A-B (A <= B), comma-separated, no spaces: "1-3", "1,2,5", "1-3,7".
// Each id once, at most kMaxFollowers in all. On success *ids is sorted; otherwise false with a
// message naming the bad item in *error (*ids unchanged).
bool parse_fleet_ids(const std::string& spec, std::vector<std::uint32_t>* ids, std::string* error);

}  // namespace ground
