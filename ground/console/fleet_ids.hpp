// The fleet the operator expects (--fleet): the spacecraft ids the console follows. With it, a
// sample, event or ack from any other id is refused and counted (Console::not_in_fleet) and
// never takes one of the kMaxFollowers rows, so a forger writing ids nobody flies cannot push
// the real followers out of the fleet view nor make @all wait for them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ground {

// A spacecraft id written plainly: 1..fsw::io::kMaxSpacecraftId (io/channel_names.hpp), digits
// only, no sign, no leading zero ("2", not "02"). The --fleet items, select, @K and the limits
// file's [follower.<K>] sections all read ids with it.
bool parse_spacecraft_id(const std::string& s, std::uint32_t* id);
// "1..N" (N = kMaxSpacecraftId): the ids parse_spacecraft_id accepts, for messages.
std::string spacecraft_id_range();

// Ids and ranges A-B (A <= B), comma-separated, no spaces: "1-3", "1,2,5", "1-3,7".
// Each id once, at most kMaxFollowers in all. On success *ids is sorted; otherwise false with a
// message naming the bad item in *error (*ids unchanged).
bool parse_fleet_ids(const std::string& spec, std::vector<std::uint32_t>* ids, std::string* error);

}  // namespace ground
