#include "console/console.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "console/format.hpp"
#include "console/points.hpp"

namespace ground {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double percentile(std::vector<std::int64_t> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p / 100.0 * static_cast<double>(v.size() - 1) + 0.5);
  return static_cast<double>(v[std::min(i, v.size() - 1)]);
}

std::size_t LatencyStats::bin(std::uint64_t v) {
  if (v < kSub) return static_cast<std::size_t>(v);
  const int k = 63 - __builtin_clzll(v);  // >= kSubBits
  const std::uint64_t sub = (v >> (k - kSubBits)) & (kSub - 1);
  return kSub + static_cast<std::size_t>(k - kSubBits) * kSub + static_cast<std::size_t>(sub);
}

double LatencyStats::bin_mid(std::size_t b) {
  if (b < kSub) return static_cast<double>(b);
  const int k = static_cast<int>((b - kSub) / kSub) + kSubBits;
  const double sub = static_cast<double>((b - kSub) % kSub);
  const double width = std::ldexp(1.0, k - kSubBits);
  return std::ldexp(1.0, k) + (sub + 0.5) * width;
}

void LatencyStats::add(std::int64_t v) {
  if (n_ == 0 || v < min_) min_ = v;
  if (n_ == 0 || v > max_) max_ = v;
  ++n_;
  ++bins_[bin(v < 0 ? 0u : static_cast<std::uint64_t>(v))];  // negative (clock skew): bin 0
}

double LatencyStats::percentile(double p) const {
  if (n_ == 0) return 0.0;
  if (p >= 100.0) return static_cast<double>(max_);
  const auto rank = static_cast<std::uint64_t>(p / 100.0 * static_cast<double>(n_ - 1) + 0.5);
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen > rank) {
      return std::clamp(bin_mid(b), static_cast<double>(min_), static_cast<double>(max_));
    }
  }
  return static_cast<double>(max_);
}

const char* to_string(TelemetryRejection r) {
  switch (r) {
    case TelemetryRejection::kNone: return "none";
    case TelemetryRejection::kJumpAhead: return "jump_ahead";
    case TelemetryRejection::kBackwards: return "backwards";
    case TelemetryRejection::kDuplicate: return "duplicate";
    case TelemetryRejection::kCount: break;
  }
  return "?";
}

std::uint64_t Console::telemetry_rejected_total() const {
  std::uint64_t n = 0;
  for (const auto c : tlm_rejected_) n += c;
  return n;
}

Console::Console(const Options& o) : opt_(o), fleet_(o.stale_s, o.lost_s) {
  next_cmd_ = (static_cast<std::uint64_t>(getpid()) << 32) | 1u;
}

void Console::add_log(int severity, const std::string& text) {
  LogLine l{now_ns(), severity, text};
  if (on_log) on_log(l);
  log_.push_back(l);
  while (log_.size() > 500) log_.pop_front();
}

bool Console::stale(std::int64_t now) const {
  return !latest_ || static_cast<double>(now - latest_recv_ns_) > opt_.stale_s * 1e9;
}

// The first row the recorder cannot write is an error on the console (once: a full disk fails
// every later row too; the count is in the summary).
void Console::record(bool written) {
  if (written || record_error_reported_) return;
  record_error_reported_ = true;
  add_log(3, "REC-ERROR recording stopped: " + recorder_.error() + " (rows already written are kept)");
}

void Console::log_rejection(std::uint64_t count, const std::string& text) {
  if (count <= 10 || count % 1000 == 0) add_log(3, text + " (" + std::to_string(count) + " so far)");
}

TelemetryRejection Console::check_sequence(const Telemetry& t, std::int64_t now, bool* resync) {
  *resync = false;
  if (!latest_) return TelemetryRejection::kNone;  // the first sample (a late joiner's too)
  const std::uint64_t last = latest_->seq;
  TelemetryRejection r = TelemetryRejection::kNone;
  if (t.seq == last) r = TelemetryRejection::kDuplicate;
  else if (t.seq < last) r = TelemetryRejection::kBackwards;
  else if (t.seq - last > kSeqWindow) r = TelemetryRejection::kJumpAhead;
  if (r == TelemetryRejection::kNone) {
    candidate_run_ = 0;
    return r;
  }
  const bool follows = candidate_run_ > 0 && t.seq > candidate_seq_ && t.seq - candidate_seq_ <= kSeqWindow;
  candidate_run_ = follows ? candidate_run_ + 1 : 1;
  candidate_seq_ = t.seq;
  const bool silent = static_cast<double>(now - latest_recv_ns_) > opt_.stale_s * 1e9;
  if (candidate_run_ >= kResyncSamples && silent) {
    candidate_run_ = 0;
    *resync = true;
    return TelemetryRejection::kNone;
  }
  return r;
}

void Console::on_telemetry(const Telemetry& t, std::int64_t now) {
  const bool fleet_ok = fleet_.on_telemetry(t, now, limits_);
  if (t.spacecraft_id != opt_.spacecraft_id) {  // another follower: its fleet row and the recording
    if (fleet_ok) record(recorder_.telemetry(t, now));
    return;
  }
  bool resync = false;
  const TelemetryRejection rej = check_sequence(t, now, &resync);
  if (rej != TelemetryRejection::kNone) {
    const auto n = ++tlm_rejected_[static_cast<std::size_t>(rej)];
    log_rejection(n, "TLM-REJECTED seq=" + std::to_string(t.seq) + " after seq=" + std::to_string(latest_->seq) +
                         " (" + to_string(rej) + ")");
    return;
  }
  if (resync) {
    ++tlm_resyncs_;
    add_log(2, "TLM resynchronised: seq " + std::to_string(latest_->seq) + " -> " + std::to_string(t.seq) + " after " +
                   std::to_string(kResyncSamples) + " consistent samples (stream silent before)");
  } else if (latest_ && t.seq > latest_->seq + 1) {
    tlm_gaps_ += t.seq - latest_->seq - 1;
  }
  if (tlm_count_ == 0) first_recv_ns_ = now;
  ++tlm_count_;
  // stamp_ns is the flight CLOCK_MONOTONIC: comparable on the same host only (the SIL).
  latency_.add(now - t.stamp_ns);
  latest_ = t;
  latest_recv_ns_ = now;
  record(recorder_.telemetry(t, now));
  for (const auto& tr : limits_.update(t)) {
    char value[48];
    const int idx = point_index(tr.point);
    if (idx >= 0) show_with_unit(telemetry_points()[static_cast<std::size_t>(idx)], tr.value, value, sizeof value);
    else std::snprintf(value, sizeof value, "%.17g", tr.value);
    char buf[200];
    std::snprintf(buf, sizeof buf, "LIMIT %s %s -> %s value=%s (latched until ack)", tr.point.c_str(),
                  to_string(tr.from_latched), to_string(tr.to_latched), value);
    add_log(severity(tr.to_latched) >= 2 ? 3 : 2, buf);
  }
}

// Every spacecraft's events are kept, logged and recorded (a follower that goes SAFE says so in
// an event, whichever follower the detail view shows); another follower's carry its id.
void Console::on_event(const Event& e, std::int64_t now) {
  const bool selected = e.spacecraft_id == opt_.spacecraft_id;
  char who[24] = "";
  if (!selected) std::snprintf(who, sizeof who, "sc %u: ", e.spacecraft_id);
  ++evt_count_;
  if (event_texts_.size() == kKeepEvents) event_texts_.pop_front();
  event_texts_.emplace_back(std::string(who) + e.text);
  record(recorder_.event(e, now));
  char t[32];
  char buf[200];
  std::snprintf(buf, sizeof buf, "EVT t=%s %s%s", engineering(e.t, "s", t, sizeof t, 6), who, e.text);
  add_log(e.severity, buf);
}

void Console::on_ack(const CommandAck& a, std::int64_t now) {
  if (a.spacecraft_id != opt_.spacecraft_id) return;
  AckRejection why = AckRejection::kNone;
  const auto stage = static_cast<fd::Stage>(a.stage);
  char buf[200];
  if (!verification_.on_ack(a, now, &why)) {
    std::snprintf(buf, sizeof buf, "ACK-REJECTED id=%llu %s %s (%s)", static_cast<unsigned long long>(a.cmd_id),
                  fd::to_string(static_cast<fd::CommandKind>(a.kind)), fd::to_string(stage), to_string(why));
    log_rejection(verification_.rejected(why), buf);
    return;
  }
  record(recorder_.ack(a, now));
  std::snprintf(buf, sizeof buf, "ACK id=%llu %s %s%s%s", static_cast<unsigned long long>(a.cmd_id),
                fd::to_string(static_cast<fd::CommandKind>(a.kind)), fd::to_string(stage),
                a.text[0] ? ": " : "", a.text);
  const int sev = (stage == fd::Stage::kRejected || stage == fd::Stage::kFailed) ? 3 : 1;
  add_log(sev, buf);
}

void Console::pump() {
  link_.poll([this](const Telemetry& t) { on_telemetry(t, now_ns()); },
             [this](const Event& e) { on_event(e, now_ns()); },
             [this](const CommandAck& a) { on_ack(a, now_ns()); });
  for (const auto id : fleet_.newly_lost(now_ns())) {
    if (fleet_.rows().size() < 2) break;  // a single spacecraft: the stale marking says it
    add_log(3, "FLEET sc " + std::to_string(id) + " LOST: no telemetry for " +
                   std::to_string(static_cast<int>(opt_.lost_s)) + " s");
  }
  for (const auto id : verification_.check_timeouts(now_ns(), static_cast<std::int64_t>(opt_.command_timeout_s * 1e9))) {
    add_log(3, "ACK id=" + std::to_string(id) + " TIMED_OUT (no final stage in time)");
  }
}

bool Console::take_address(std::string* line, std::uint32_t* target, bool* handled, std::string* message) {
  *target = opt_.spacecraft_id;
  *handled = false;
  const auto begin = line->find_first_not_of(' ');
  *line = begin == std::string::npos ? "" : line->substr(begin);
  const auto word_end = line->find(' ');
  const std::string first = line->substr(0, word_end);
  const auto rest_begin = word_end == std::string::npos ? std::string::npos : line->find_first_not_of(' ', word_end);
  const std::string rest = rest_begin == std::string::npos ? "" : line->substr(rest_begin);
  auto parse_id = [](const std::string& s, std::uint32_t* id) {
    if (s.empty() || s.size() > 3 || s.find_first_not_of("0123456789") != std::string::npos) return false;
    *id = static_cast<std::uint32_t>(std::stoul(s));
    return *id >= 1;
  };
  if (first == "select") {
    std::uint32_t id = 0;
    *handled = true;
    if (!parse_id(rest, &id)) {
      *message = "CMD-ERROR select: a spacecraft id 1..999";
      add_log(3, *message);
      return false;
    }
    opt_.spacecraft_id = id;
    latest_.reset();  // the detail view follows the newly selected stream from its next sample
    candidate_run_ = 0;
    *message = "SELECT sc " + std::to_string(id);
    add_log(1, *message);
    return true;
  }
  if (first.empty() || first[0] != '@') return true;
  if (first == "@all") {
    *target = fsw::interfaces::kBroadcastSpacecraftId;
  } else if (!parse_id(first.substr(1), target)) {
    *handled = true;
    *message = "CMD-ERROR address: @all or @K (K a spacecraft id 1..999)";
    add_log(3, *message);
    return false;
  }
  *line = rest;
  return true;
}

std::string Console::execute(const std::string& line_in, bool* quit) {
  std::string line = line_in;
  std::uint32_t target = 0;
  bool handled = false;
  std::string message;
  if (!take_address(&line, &target, &handled, &message) || handled) return message;
  ParsedLine p;
  std::string err;
  if (!parse_command_line(line, &p, &err)) {
    add_log(3, "CMD-ERROR " + err);
    return err;
  }
  switch (p.type) {
    case ParsedLine::Type::kQuit:
      *quit = true;
      return "quit";
    case ParsedLine::Type::kHelp:
      add_log(1, command_help());
      return command_help();
    case ParsedLine::Type::kAckLimit: {
      const bool ok = limits_.acknowledge(p.argument);
      const std::string m = ok ? "LIMIT-ACK " + p.argument : "LIMIT-ACK unknown point '" + p.argument + "'";
      add_log(ok ? 1 : 3, m);
      return m;
    }
    case ParsedLine::Type::kTelecommand:
      break;
  }
  p.cmd.spacecraft_id = target;
  if (link_.read_only()) {
    const std::string m = "CMD-REFUSED read-only participant (no permission to publish commands): " + line_in;
    add_log(3, m);
    return m;
  }
  if (!signer_.enabled() && !opt_.insecure) {
    const std::string m = "CMD-REFUSED no command key (--command-key; --insecure sends unauthenticated): " + line_in;
    add_log(3, m);
    return m;
  }
  p.cmd.cmd_id = next_cmd_++;
  if (link_.command_readers() == 0) {
    add_log(2, "CMD no flight command reader matched yet; sending anyway (will time out if lost)");
  }
  formation_ground_Telecommand wire = to_wire(p.cmd, opt_.origin);
  std::string sign_error;
  if (signer_.enabled() && !signer_.sign(&p.cmd, &wire, &sign_error)) {
    const std::string m = "CMD-REFUSED " + sign_error + ": " + line_in;
    add_log(3, m);
    return m;
  }
  const bool ok = link_.send(wire);
  verification_.sent(p.cmd.cmd_id, line_in, now_ns(), static_cast<int>(p.cmd.kind));
  const std::string m = std::string(ok ? "SENT id=" : "SEND-FAILED id=") + std::to_string(p.cmd.cmd_id) + " " + line_in;
  add_log(ok ? 1 : 3, m);
  return m;
}

}  // namespace ground
