#include "console/commands.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <sstream>

#include "console/text.hpp"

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
         "target DX DY DZ (m off the leader's centre, ECI) | reconfig SIZE_M WITHIN_S | retire KEY_ID | ack POINT|all | "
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
  } else if (verb == "retire") {
    if (!want(1) || !numbers(1)) return false;
    p.cmd.kind = fd::CommandKind::kRetireKey;
    if (checked && (p.cmd.args[0] != std::floor(p.cmd.args[0]) || !in(p.cmd.args[0], 1.0, 4294967295.0))) {
      *error = "retire: a command key id, 1..4294967295";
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

const char* to_string(AckRejection r) {
  switch (r) {
    case AckRejection::kNone: return "none";
    case AckRejection::kUnknownCommand: return "unknown_command";
    case AckRejection::kAfterFinal: return "after_final";
    case AckRejection::kDuplicateStage: return "duplicate_stage";
    case AckRejection::kOutOfOrder: return "out_of_order";
    case AckRejection::kBadStage: return "bad_stage";
    case AckRejection::kKindMismatch: return "kind_mismatch";
    case AckRejection::kNotAddressed: return "not_addressed";
    case AckRejection::kCount: break;
  }
  return "?";
}

const CommandLeg* CommandRecord::leg(std::uint32_t spacecraft_id) const {
  for (const auto& l : legs) {
    if (l.spacecraft_id == spacecraft_id) return &l;
  }
  return nullptr;
}

namespace {

bool bad_final(fd::Stage s) { return s == fd::Stage::kRejected || s == fd::Stage::kFailed || s == fd::Stage::kTimedOut; }

// The record's own fields from its legs (see CommandRecord).
void aggregate(CommandRecord* r) {
  r->final = !r->legs.empty();
  r->any = false;
  r->stages = r->legs.empty() ? std::vector<fd::Stage>{} : r->legs.front().stages;
  for (const auto& l : r->legs) {
    r->final = r->final && l.final;
    r->any = r->any || l.any;
    std::size_t n = 0;
    while (n < r->stages.size() && n < l.stages.size() && r->stages[n] == l.stages[n]) ++n;
    r->stages.resize(n);
  }
  if (r->legs.size() == 1) {
    r->last = r->legs.front().last;
    r->reason = r->legs.front().reason;
    return;
  }
  r->reason.clear();
  r->last = r->stages.empty() ? fd::Stage::kReceived : r->stages.back();
  bool bad = false;
  for (const auto& l : r->legs) {
    if (!bad && l.final && bad_final(l.last)) {
      r->last = l.last;
      bad = true;
    }
    if (!l.reason.empty()) {
      if (!r->reason.empty()) r->reason += "; ";
      r->reason += "sc " + std::to_string(l.spacecraft_id) + ": " + l.reason;
    }
  }
}

// The stages the flight software sends, in order: RECEIVED, then ACCEPTED or REJECTED, then
// (after ACCEPTED) EXECUTED or FAILED.
AckRejection next_stage_check(const CommandLeg& r, fd::Stage s) {
  if (s > fd::Stage::kFailed) return AckRejection::kBadStage;  // kTimedOut is the ground's
  if (r.final) return AckRejection::kAfterFinal;
  for (const auto seen : r.stages) {
    if (seen == s) return AckRejection::kDuplicateStage;
  }
  const bool ok = r.any ? ((r.last == fd::Stage::kReceived && (s == fd::Stage::kAccepted || s == fd::Stage::kRejected)) ||
                           (r.last == fd::Stage::kAccepted && (s == fd::Stage::kExecuted || s == fd::Stage::kFailed)))
                        : s == fd::Stage::kReceived;
  return ok ? AckRejection::kNone : AckRejection::kOutOfOrder;
}

}  // namespace

FollowerCommandStats* VerificationTracker::stats(std::uint32_t spacecraft_id) {
  for (auto& [id, s] : per_follower_) {
    if (id == spacecraft_id) return &s;
  }
  return nullptr;
}

const FollowerCommandStats* VerificationTracker::stats_of(std::uint32_t spacecraft_id) const {
  for (const auto& [id, s] : per_follower_) {
    if (id == spacecraft_id) return &s;
  }
  return nullptr;
}

void VerificationTracker::sent(std::uint64_t cmd_id, const std::string& text, std::int64_t now_ns, int kind,
                               std::uint32_t target, const std::vector<std::uint32_t>& addressed) {
  CommandRecord r;
  r.cmd_id = cmd_id;
  r.text = printable(text);  // shown on the dashboard and in the summary
  r.sent_ns = now_ns;
  r.kind = kind;
  r.target = target;
  for (const auto id : addressed) {
    if (r.legs.size() == kMaxFollowers || r.leg(id) != nullptr) continue;
    r.legs.push_back(CommandLeg{id, {}, {}, false, fd::Stage::kReceived, false});
    FollowerCommandStats* st = stats(id);
    if (st == nullptr && per_follower_.size() < kMaxFollowers) {
      per_follower_.emplace_back(id, FollowerCommandStats{});
      st = &per_follower_.back().second;
    }
    if (st != nullptr) ++st->sent;
  }
  aggregate(&r);
  const auto old = records_.find(cmd_id);
  if (old != records_.end()) {  // an id used twice (not by this console): forget the old one
    if (old->second.final) completed_.erase(std::find(completed_.begin(), completed_.end(), cmd_id));
    records_.erase(old);
  }
  const bool final = r.final;  // no leg at all: nothing to wait for
  records_.emplace(cmd_id, std::move(r));
  if (final) completed(cmd_id);
  if (outstanding() > kMaxOutstanding) {
    for (auto& [id, o] : records_) {
      if (o.final) continue;
      for (auto& l : o.legs) {
        if (!l.final) apply(&o, &l, fd::Stage::kTimedOut, "too many outstanding commands");
      }
      completed(id);
      break;
    }
  }
}

void VerificationTracker::apply(CommandRecord* r, CommandLeg* leg, fd::Stage stage, const std::string& reason) {
  FollowerCommandStats* st = stats(leg->spacecraft_id);
  if (st != nullptr && !leg->any && stage != fd::Stage::kTimedOut) ++st->acked;
  leg->stages.push_back(stage);
  leg->last = stage;
  if (stage != fd::Stage::kTimedOut) leg->any = true;
  // The reason is the flight's text off the network: kept escaped, as it is shown.
  if (stage == fd::Stage::kRejected || stage == fd::Stage::kFailed || stage == fd::Stage::kTimedOut) leg->reason = printable(reason);
  if (stage == fd::Stage::kRejected || stage == fd::Stage::kExecuted || stage == fd::Stage::kFailed ||
      stage == fd::Stage::kTimedOut) {
    leg->final = true;
    if (st != nullptr) {
      if (stage == fd::Stage::kExecuted) ++st->executed;
      else if (stage == fd::Stage::kRejected) ++st->rejected;
      else if (stage == fd::Stage::kFailed) ++st->failed;
      else ++st->timed_out;
    }
  }
  aggregate(r);
}

void VerificationTracker::completed(std::uint64_t cmd_id) {
  completed_.push_back(cmd_id);
  while (completed_.size() > kKeepCompleted) {
    records_.erase(completed_.front());
    completed_.pop_front();
    ++completed_dropped_;
  }
}

std::uint64_t VerificationTracker::rejected_total() const {
  std::uint64_t n = 0;
  for (const auto c : rejected_) n += c;
  return n;
}

bool VerificationTracker::on_ack(const CommandAck& ack, std::int64_t /*now_ns*/, AckRejection* why) {
  AckRejection rej = AckRejection::kNone;
  const auto it = records_.find(ack.cmd_id);
  const auto stage = static_cast<fd::Stage>(ack.stage);
  CommandLeg* leg = nullptr;
  if (it == records_.end()) {
    rej = AckRejection::kUnknownCommand;
  } else {
    for (auto& l : it->second.legs) {
      if (l.spacecraft_id == ack.spacecraft_id) leg = &l;
    }
    if (leg == nullptr) rej = AckRejection::kNotAddressed;
    else if (it->second.kind >= 0 && it->second.kind != static_cast<int>(ack.kind) && !leg->final) rej = AckRejection::kKindMismatch;
    else rej = next_stage_check(*leg, stage);
  }
  if (why != nullptr) *why = rej;
  if (rej != AckRejection::kNone) {
    ++rejected_[static_cast<std::size_t>(rej)];
    if (FollowerCommandStats* st = stats(ack.spacecraft_id)) ++st->acks_rejected;
    return false;
  }
  CommandRecord& r = it->second;
  const bool was_final = r.final;
  apply(&r, leg, stage, ack.text);
  if (r.final && !was_final) completed(r.cmd_id);
  return true;
}

std::vector<TimedOut> VerificationTracker::check_timeouts(std::int64_t now_ns, std::int64_t timeout_ns) {
  std::vector<TimedOut> out;
  std::vector<std::uint64_t> done;
  for (auto& [id, r] : records_) {
    if (r.final || now_ns - r.sent_ns <= timeout_ns) continue;
    for (auto& l : r.legs) {
      if (l.final) continue;
      apply(&r, &l, fd::Stage::kTimedOut, "");
      out.push_back(TimedOut{id, l.spacecraft_id, r.kind});
    }
    if (r.final) done.push_back(id);
  }
  for (const auto id : done) completed(id);
  return out;
}

std::string VerificationTracker::stages_text(const CommandRecord& r) {
  auto leg_text = [](const std::vector<fd::Stage>& stages) {
    std::string s;
    for (std::size_t i = 0; i < stages.size(); ++i) {
      if (i) s += " > ";
      s += fd::to_string(stages[i]);
    }
    return s.empty() ? std::string("SENT") : s;
  };
  if (r.legs.size() <= 1) {
    std::string s = leg_text(r.stages);
    if (!r.reason.empty()) s += " (" + r.reason + ")";
    return s;
  }
  // A broadcast: where each follower is ("sc 1 EXECUTED, sc 2 REJECTED (reason), sc 3 SENT").
  std::string s;
  for (const auto& l : r.legs) {
    if (!s.empty()) s += ", ";
    s += "sc " + std::to_string(l.spacecraft_id) + " " + (l.stages.empty() ? "SENT" : fd::to_string(l.last));
    if (!l.reason.empty()) s += " (" + l.reason + ")";
  }
  return s;
}

}  // namespace ground
