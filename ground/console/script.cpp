#include "console/script.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "config/ranges.hpp"

namespace ground {

namespace {

constexpr std::size_t kQuotedChars = 60;  // of a bad value in the message

std::string quoted(const std::string& value) {
  std::string q(1, '\'');
  q.append(value, 0, kQuotedChars);
  if (value.size() <= kQuotedChars) return q.append(1, '\'');
  return q.append("...' (").append(std::to_string(value.size())).append(" bytes)");
}

bool is_space(char c) { return c == ' ' || c == '\t'; }

}  // namespace

bool parse_script_action(const std::string& value, bool mission_time, ScriptAction* out, std::string* error) {
  const char* option = mission_time ? "--at-t" : "--at";
  const double max_s = mission_time ? fsw::config::kMaxManoeuvreTimeS : kMaxSessionS;
  char want[96];
  std::snprintf(want, sizeof want, " (want '%s COMMAND', %s in [0, %.0f] s)", mission_time ? "T" : "SECONDS",
                mission_time ? "T" : "SECONDS", max_s);
  auto bad = [&](const std::string& why) {
    std::string e(option);
    e.append(" ").append(quoted(value)).append(": ").append(why).append(want);
    *error = std::move(e);
    return false;
  };
  if (value.size() > kMaxScriptLineBytes) {
    return bad("longer than " + std::to_string(kMaxScriptLineBytes) + " bytes");
  }
  std::size_t begin = 0;
  while (begin < value.size() && is_space(value[begin])) ++begin;
  std::size_t end = begin;
  while (end < value.size() && !is_space(value[end])) ++end;
  const std::string time = value.substr(begin, end - begin);
  if (time.empty()) return bad("no time");
  char* stop = nullptr;
  const double t = std::strtod(time.c_str(), &stop);
  const std::string shown = "'" + time + "'";
  if (stop != time.c_str() + time.size()) return bad(shown + " is not a number");
  if (!std::isfinite(t)) return bad(shown + " is not a finite number");
  // strtod also reads hexadecimal ("0x10" = 16 s): a time is written in decimal.
  if (time.find_first_not_of("0123456789+-.eE") != std::string::npos) return bad(shown + " is not a decimal number");
  if (t < 0.0 || t > max_s) return bad(shown + " is out of range");
  std::size_t cmd = end;
  while (cmd < value.size() && is_space(value[cmd])) ++cmd;
  if (cmd == value.size()) return bad("no command after the time");
  std::size_t last = value.size();
  while (last > cmd && is_space(value[last - 1])) --last;
  out->at_s = t;
  out->line = value.substr(cmd, last - cmd);
  out->mission_time = mission_time;
  out->done = false;
  return true;
}

}  // namespace ground
