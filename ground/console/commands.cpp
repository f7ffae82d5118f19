#include "console/commands.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

namespace ground {

namespace {

bool parse_number(const std::string& s, double* v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  const auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

std::vector<std::string> split(const std::string& line) {
  std::istringstream is(line);
  std::vector<std::string> w;
  std::string s;
  while (is >> s) w.push_back(s);
  return w;
}

bool in(double v, double lo, double hi) { return v >= lo && v <= hi; }

}  // namespace

std::string command_help() {
  return "noop | mode standby|keep|safe|reconfig | rho0 M | gains ALPHA BETA | "
         "target DX DY DZ (m off the leader's centre, ECI) | reconfig SIZE_M WITHIN_S | ack POINT|all | "
         "!<cmd> (skip ground range check) | quit";
}

bool parse_command_line(const std::string& raw, ParsedLine* out, std::string* error) {
  std::string line = raw;
  bool checked = true;
  const auto first = line.find_first_not_of(" \t");
  if (first != std::string::npos && line[first] == '!') {
    checked = false;
    line.erase(0, first + 1);
  }
  const auto w = split(line);
  if (w.empty()) {
    *error = "empty command";
    return false;
  }
  ParsedLine p;
  p.checked = checked;
  const std::string& verb = w[0];
  auto want = [&](std::size_t n) {
    if (w.size() != n + 1) {
      *error = verb + ": expected " + std::to_string(n) + " argument(s), got " + std::to_string(w.size() - 1);
      return false;
    }
    return true;
  };
  auto numbers = [&](std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!parse_number(w[i + 1], &p.cmd.args[i])) {
        *error = verb + ": '" + w[i + 1] + "' is not a finite number";
        return false;
      }
    }
    return true;
  };
  const fd::CommandLimits lim{};
  if (verb == "help") {
    p.type = ParsedLine::Type::kHelp;
  } else if (verb == "quit" || verb == "exit") {
    p.type = ParsedLine::Type::kQuit;
  } else if (verb == "ack") {
    if (!want(1)) return false;
    p.type = ParsedLine::Type::kAckLimit;
    p.argument = w[1];
  } else if (verb == "noop") {
    if (!want(0)) return false;
    p.cmd.kind = fd::CommandKind::kNoop;
  } else if (verb == "mode") {
    if (!want(1)) return false;
    p.cmd.kind = fd::CommandKind::kSetMode;
    const std::string& m = w[1];
    fsw::interfaces::Mode to{};
    if (fsw::interfaces::mode_from_name(m, &to) && fsw::interfaces::mode_info(to).command_word != nullptr) {
      p.cmd.args[0] = static_cast<double>(fsw::interfaces::mode_index(to));
    } else if (!checked && parse_number(m, &p.cmd.args[0])) {
    } else {
      *error = "mode: expected standby, keep, safe or reconfig, got '" + m + "'";
      return false;
    }
  } else if (verb == "rho0") {
    if (!want(1) || !numbers(1)) return false;
    p.cmd.kind = fd::CommandKind::kSetRho0;
    if (checked && !in(p.cmd.args[0], lim.rho0_min_m, lim.rho0_max_m)) {
      *error = "rho0: " + w[1] + " m outside [" + std::to_string(lim.rho0_min_m) + ", " +
               std::to_string(lim.rho0_max_m) + "] m";
      return false;
    }
  } else if (verb == "gains") {
    if (!want(2) || !numbers(2)) return false;
    p.cmd.kind = fd::CommandKind::kSetGains;
    if (checked && (!in(p.cmd.args[0], lim.gain_min, lim.gain_max) || !in(p.cmd.args[1], lim.gain_min, lim.gain_max))) {
      *error = "gains: alpha and beta must be in [1e-6, 1]";
      return false;
    }
  } else if (verb == "target") {
    if (!want(3) || !numbers(3)) return false;
    p.cmd.kind = fd::CommandKind::kSetTarget;
    const double r = std::sqrt(p.cmd.args[0] * p.cmd.args[0] + p.cmd.args[1] * p.cmd.args[1] + p.cmd.args[2] * p.cmd.args[2]);
    if (checked && r > lim.target_max_m) {
      *error = "target: |position| above 1e9 m";
      return false;
    }
  } else if (verb == "reconfig") {
    if (!want(2) || !numbers(2)) return false;
    p.cmd.kind = fd::CommandKind::kStartReconfig;
    if (checked && (!in(p.cmd.args[0], lim.reconfig_size_min_m, lim.reconfig_size_max_m) ||
                    !in(p.cmd.args[1], lim.reconfig_duration_min_s, lim.reconfig_duration_max_s))) {
      *error = "reconfig: size in [100, 10000] m and duration in [60, 86400] s";
      return false;
    }
  } else {
    *error = "unknown command '" + verb + "' (" + command_help() + ")";
    return false;
  }
  *out = p;
  return true;
}

formation_ground_Telecommand to_wire(const fd::Telecommand& c, const std::string& origin) {
  formation_ground_Telecommand w{};
  w.spacecraft_id = c.spacecraft_id;
  w.cmd_id = c.cmd_id;
  w.kind = static_cast<std::uint8_t>(c.kind);
  for (std::size_t i = 0; i < fd::kNumArgs; ++i) w.args[i] = c.args[i];
  std::strncpy(w.origin, origin.c_str(), sizeof(w.origin) - 1);
  return w;
}

void VerificationTracker::sent(std::uint64_t cmd_id, const std::string& text, std::int64_t now_ns) {
  CommandRecord r;
  r.cmd_id = cmd_id;
  r.text = text;
  r.sent_ns = now_ns;
  records_[cmd_id] = r;
}

bool VerificationTracker::on_ack(const CommandAck& ack, std::int64_t now_ns) {
  auto it = records_.find(ack.cmd_id);
  if (it == records_.end()) {
    CommandRecord r;
    r.cmd_id = ack.cmd_id;
    r.text = std::string(fd::to_string(static_cast<fd::CommandKind>(ack.kind))) + " (history)";
    r.sent_ns = now_ns;
    it = records_.emplace(ack.cmd_id, r).first;
  }
  CommandRecord& r = it->second;
  const auto stage = static_cast<fd::Stage>(ack.stage);
  for (const auto s : r.stages) {
    if (s == stage) return false;  // duplicate (transient-local replay)
  }
  r.stages.push_back(stage);
  r.last = stage;
  r.any = true;
  if (stage == fd::Stage::kRejected || stage == fd::Stage::kFailed) {
    r.reason = ack.text;
  }
  if (stage == fd::Stage::kRejected || stage == fd::Stage::kExecuted || stage == fd::Stage::kFailed) {
    r.final = true;
  }
  return true;
}

std::vector<std::uint64_t> VerificationTracker::check_timeouts(std::int64_t now_ns, std::int64_t timeout_ns) {
  std::vector<std::uint64_t> out;
  for (auto& [id, r] : records_) {
    if (!r.final && now_ns - r.sent_ns > timeout_ns) {
      r.final = true;
      r.last = fd::Stage::kTimedOut;
      r.stages.push_back(fd::Stage::kTimedOut);
      out.push_back(id);
    }
  }
  return out;
}

std::string VerificationTracker::stages_text(const CommandRecord& r) {
  std::string s;
  for (std::size_t i = 0; i < r.stages.size(); ++i) {
    if (i) s += " > ";
    s += fd::to_string(r.stages[i]);
  }
  if (s.empty()) s = "SENT";
  if (!r.reason.empty()) s += " (" + r.reason + ")";
  return s;
}

}  // namespace ground
