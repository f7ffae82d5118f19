#include "console/fleet_ids.hpp"

#include <algorithm>

#include "io/channel_names.hpp"
#include "link/ground_link.hpp"

namespace ground {

bool parse_spacecraft_id(const std::string& s, std::uint32_t* id) {
  // At most as many digits as the largest id, so the conversion below cannot overflow.
  const std::size_t max_digits = std::to_string(fsw::io::kMaxSpacecraftId).size();
  if (s.empty() || s.size() > max_digits || s[0] == '0' || s.find_first_not_of("0123456789") != std::string::npos) {
    return false;
  }
  const unsigned long v = std::stoul(s);
  if (v > fsw::io::kMaxSpacecraftId) return false;
  *id = static_cast<std::uint32_t>(v);
  return true;
}

std::string spacecraft_id_range() { return "1.." + std::to_string(fsw::io::kMaxSpacecraftId); }

bool parse_fleet_ids(const std::string& spec, std::vector<std::uint32_t>* ids, std::string* error) {
  const std::string range = spacecraft_id_range();
  const std::string want = " (want ids " + range + " and ranges A-B, comma-separated, e.g. 1-3 or 1,2,5)";
  auto bad = [&](const std::string& why) {
    *error = "--fleet '" + spec + "': " + why + want;
    return false;
  };
  if (spec.empty()) return bad("empty");
  std::vector<std::uint32_t> out;
  std::size_t begin = 0;
  while (begin <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', begin), spec.size());
    const std::string item = spec.substr(begin, end - begin);
    if (item.empty()) return bad("an empty item");
    const std::size_t dash = item.find('-');
    std::uint32_t lo = 0, hi = 0;
    if (dash == std::string::npos) {
      if (!parse_spacecraft_id(item, &lo)) return bad("'" + item + "' is not a spacecraft id " + range);
      hi = lo;
    } else if (!parse_spacecraft_id(item.substr(0, dash), &lo) || !parse_spacecraft_id(item.substr(dash + 1), &hi)) {
      return bad("'" + item + "' is not a range A-B of spacecraft ids " + range);
    } else if (lo > hi) {
      return bad("range '" + item + "' runs backwards");
    }
    for (std::uint32_t id = lo; id <= hi; ++id) {
      if (std::find(out.begin(), out.end(), id) != out.end()) return bad("id " + std::to_string(id) + " listed twice");
      // Checked per id, so a range over every id stops at once rather than building a long list.
      if (out.size() == kMaxFollowers) return bad("more than " + std::to_string(kMaxFollowers) + " ids");
      out.push_back(id);
    }
    begin = end + 1;
  }
  std::sort(out.begin(), out.end());
  *ids = std::move(out);
  return true;
}

}  // namespace ground
