#include "console/fleet_ids.hpp"

#include <algorithm>

#include "link/ground_link.hpp"

namespace ground {

namespace {

constexpr std::uint32_t kMaxId = 999;

// A spacecraft id written plainly: 1..999, digits only, no leading zero.
bool parse_id(const std::string& s, std::uint32_t* id) {
  if (s.empty() || s.size() > 3 || s[0] == '0' || s.find_first_not_of("0123456789") != std::string::npos) return false;
  *id = static_cast<std::uint32_t>(std::stoul(s));
  return *id <= kMaxId;
}

}  // namespace

bool parse_fleet_ids(const std::string& spec, std::vector<std::uint32_t>* ids, std::string* error) {
  const std::string want = " (want ids 1..999 and ranges A-B, comma-separated, e.g. 1-3 or 1,2,5)";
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
      if (!parse_id(item, &lo)) return bad("'" + item + "' is not a spacecraft id 1..999");
      hi = lo;
    } else if (!parse_id(item.substr(0, dash), &lo) || !parse_id(item.substr(dash + 1), &hi)) {
      return bad("'" + item + "' is not a range A-B of spacecraft ids 1..999");
    } else if (lo > hi) {
      return bad("range '" + item + "' runs backwards");
    }
    for (std::uint32_t id = lo; id <= hi; ++id) {
      if (std::find(out.begin(), out.end(), id) != out.end()) return bad("id " + std::to_string(id) + " listed twice");
      // Checked per id, so a range like 1-999 stops at once rather than building a long list.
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
