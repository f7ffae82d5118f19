#include "console/console.hpp"

#include <unistd.h>

#include <algorithm>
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

Console::Console(const Options& o) : opt_(o) {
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

void Console::on_telemetry(const Telemetry& t) {
  if (t.spacecraft_id != opt_.spacecraft_id) return;
  const std::int64_t now = now_ns();
  if (latest_ && t.seq > latest_->seq + 1) tlm_gaps_ += t.seq - latest_->seq - 1;
  if (tlm_count_ == 0) first_recv_ns_ = now;
  ++tlm_count_;
  // stamp_ns is the flight CLOCK_MONOTONIC: comparable on the same host only (the SIL).
  latencies_.push_back(now - t.stamp_ns);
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

void Console::on_event(const Event& e) {
  if (e.spacecraft_id != opt_.spacecraft_id) return;
  ++evt_count_;
  event_texts_.emplace_back(e.text);
  record(recorder_.event(e, now_ns()));
  char t[32];
  char buf[200];
  std::snprintf(buf, sizeof buf, "EVT t=%s %s", engineering(e.t, "s", t, sizeof t, 6), e.text);
  add_log(e.severity, buf);
}

void Console::on_ack(const CommandAck& a) {
  if (a.spacecraft_id != opt_.spacecraft_id) return;
  record(recorder_.ack(a, now_ns()));
  if (!verification_.on_ack(a, now_ns())) return;
  const auto stage = static_cast<fd::Stage>(a.stage);
  char buf[200];
  std::snprintf(buf, sizeof buf, "ACK id=%llu %s %s%s%s", static_cast<unsigned long long>(a.cmd_id),
                fd::to_string(static_cast<fd::CommandKind>(a.kind)), fd::to_string(stage),
                a.text[0] ? ": " : "", a.text);
  const int sev = (stage == fd::Stage::kRejected || stage == fd::Stage::kFailed) ? 3 : 1;
  add_log(sev, buf);
}

void Console::pump() {
  link_.poll([this](const Telemetry& t) { on_telemetry(t); }, [this](const Event& e) { on_event(e); },
             [this](const CommandAck& a) { on_ack(a); });
  for (const auto id : verification_.check_timeouts(now_ns(), static_cast<std::int64_t>(opt_.command_timeout_s * 1e9))) {
    add_log(3, "ACK id=" + std::to_string(id) + " TIMED_OUT (no final stage in time)");
  }
}

std::string Console::execute(const std::string& line, bool* quit) {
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
  p.cmd.spacecraft_id = opt_.spacecraft_id;
  p.cmd.cmd_id = next_cmd_++;
  if (link_.command_readers() == 0) {
    add_log(2, "CMD no flight command reader matched yet; sending anyway (will time out if lost)");
  }
  const bool ok = link_.send(to_wire(p.cmd, opt_.origin));
  verification_.sent(p.cmd.cmd_id, line, now_ns());
  const std::string m = std::string(ok ? "SENT id=" : "SEND-FAILED id=") + std::to_string(p.cmd.cmd_id) + " " + line;
  add_log(ok ? 1 : 3, m);
  return m;
}

}  // namespace ground
