// A command-line number check (CLI11) with the scenario library's Range: the whole argument must
// be a number (strtod to its end), finite and inside the range, else the option is refused with
// "VALUE is outside RANGE". CLI::Range and CLI::NonNegativeNumber let NaN through (every
// comparison with NaN is false), so the programs use this instead. Start-up code only.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "config/table_reader.hpp"

namespace fsw::config {

// `also`: one more accepted value outside r (e.g. 0 for "off"), named in the description.
inline CLI::Validator cli_range(const Range& r, std::optional<double> also = std::nullopt) {
  std::string accepted = r.describe();
  if (also) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", *also);
    accepted += std::string(" or ") + buf;
  }
  return CLI::Validator(
      [r, also, accepted](std::string& v) {
        char* end = nullptr;
        const double d = std::strtod(v.c_str(), &end);
        const bool number = !v.empty() && end != v.c_str() && *end == '\0';
        if (number && (r.contains(d) || (also && d == *also))) return std::string();
        return v + " is outside the accepted range " + accepted;
      },
      accepted);
}

}  // namespace fsw::config
