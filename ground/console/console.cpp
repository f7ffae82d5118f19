#include "console/console.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "console/fleet_ids.hpp"
#include "console/format.hpp"
#include "console/points.hpp"
#include "console/text.hpp"

namespace ground {

namespace {

// The row the recording keeps for a follower's leg the ground declared TIMED_OUT: an ACK of that
// follower with the ground's own stage (fsw::interfaces::Stage::kTimedOut), so that the report
// shows the leg's outcome instead of a leg without a final stage.
CommandAck timed_out_ack(const TimedOut& to) {
  CommandAck a{};
  a.spacecraft_id = to.spacecraft_id;
  a.cmd_id = to.cmd_id;
  a.kind = static_cast<std::uint8_t>(to.kind >= 0 ? to.kind : static_cast<int>(fd::CommandKind::kCount));
  a.stage = static_cast<std::uint8_t>(fd::Stage::kTimedOut);
  std::snprintf(a.text, sizeof a.text, "%s", "no final stage in time");
  return a;
}

}  // namespace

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

const char* to_string(NotInFleet k) {
  switch (k) {
    case NotInFleet::kTelemetry: return "telemetry";
    case NotInFleet::kEvent: return "events";
    case NotInFleet::kAck: return "acks";
    case NotInFleet::kCount: break;
  }
  return "?";
}

Console::Console(const Options& o) : opt_(o), fleet_(o.stale_s, o.lost_s) {
  fleet_.expect(o.fleet);
  next_cmd_ = (static_cast<std::uint64_t>(getpid()) << 32) | 1u;
}

void Console::set_limits(const LimitsConfig& c) {
  limits_config_ = c;
  fleet_.configure(c);
  unseen_limits_ = LimitsMonitor(c.defs_for(opt_.spacecraft_id));
}

std::vector<std::uint32_t> Console::link_fleet() const {
  return opt_.fleet.empty() ? std::vector<std::uint32_t>{opt_.spacecraft_id} : opt_.fleet;
}

const FleetRow* Console::selected_row() const { return fleet_.row(opt_.spacecraft_id); }

const LimitsMonitor& Console::limits() const { return selected_row() != nullptr ? selected_row()->limits : unseen_limits_; }
const Telemetry* Console::latest() const { return selected_row() != nullptr ? &selected_row()->latest : nullptr; }
std::int64_t Console::latest_recv_ns() const { return selected_row() != nullptr ? selected_row()->recv_ns : 0; }
std::uint64_t Console::telemetry_count() const { return selected_row() != nullptr ? selected_row()->samples : 0; }
std::uint64_t Console::telemetry_gaps() const { return selected_row() != nullptr ? selected_row()->gaps : 0; }
std::int64_t Console::first_recv_ns() const { return selected_row() != nullptr ? selected_row()->first_recv_ns : 0; }
std::uint64_t Console::telemetry_resyncs() const { return selected_row() != nullptr ? selected_row()->resyncs : 0; }
std::uint64_t Console::telemetry_rejected_total() const {
  return selected_row() != nullptr ? selected_row()->rejected_total() : 0;
}
std::uint64_t Console::telemetry_rejected(TelemetryRejection why) const {
  return selected_row() != nullptr ? selected_row()->rejected[static_cast<std::size_t>(why)] : 0;
}

const LatencyStats& Console::latency() const {
  static const LatencyStats kNone{};
  return selected_row() != nullptr ? selected_row()->latency : kNone;
}

// Every log line goes to a terminal (stdout headless, the dashboard): whatever it quotes (an
// event text, an ack reason, a command line) reaches it escaped and bounded.
void Console::add_log(int severity, const std::string& text) {
  LogLine l{now_ns(), severity, printable(text)};
  if (on_log) on_log(l);
  log_.push_back(l);
  while (log_.size() > 500) log_.pop_front();
}

bool Console::stale(std::int64_t now) const {
  return latest() == nullptr || static_cast<double>(now - latest_recv_ns()) > opt_.stale_s * 1e9;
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

std::string Console::who(std::uint32_t spacecraft_id) const {
  return spacecraft_id == opt_.spacecraft_id ? std::string() : "sc " + std::to_string(spacecraft_id) + ": ";
}

void Console::fleet_event(std::uint32_t spacecraft_id, int severity, double t, const std::string& text,
                          std::int64_t now) {
  Event e{};
  e.spacecraft_id = spacecraft_id;
  e.severity = static_cast<std::uint8_t>(severity);
  e.t = t;
  std::snprintf(e.text, sizeof e.text, "%s", text.c_str());
  ++evt_count_;
  if (event_texts_.size() == kKeepEvents) event_texts_.pop_front();
  event_texts_.emplace_back(printable(text));
  record(recorder_.event(e, now));
  add_log(severity, text);
}

std::uint64_t Console::not_in_fleet_total() const {
  std::uint64_t n = 0;
  for (const auto c : not_in_fleet_) n += c;
  return n;
}

bool Console::in_fleet(NotInFleet kind, std::uint32_t spacecraft_id) {
  if (fleet_.listed(spacecraft_id)) return true;
  const std::uint64_t n = ++not_in_fleet_[static_cast<std::size_t>(kind)];
  log_rejection(n, std::string("FLEET-REFUSED ") + to_string(kind) + " from sc " + std::to_string(spacecraft_id) +
                       ": not in --fleet");
  return false;
}

// The log lines of one sample: its rejection, the new stream or the rejoin, its limit changes.
void Console::log_take(const Telemetry& t, const FleetTake& k, std::int64_t now) {
  const std::string w = who(t.spacecraft_id);
  if (k.rejected != TelemetryRejection::kNone) {
    log_rejection(k.row->rejected[static_cast<std::size_t>(k.rejected)],
                  "TLM-REJECTED " + w + "seq=" + std::to_string(t.seq) + " after seq=" + std::to_string(k.prev_seq) +
                      " (" + to_string(k.rejected) + ")");
    return;
  }
  char buf[200];
  if (k.rejoined) {
    std::snprintf(buf, sizeof buf, "FLEET sc %u rejoined after %.1f s LOST: seq %llu -> %llu (%s), %llu samples lost",
                  t.spacecraft_id, static_cast<double>(k.silence_ns) / 1e9, static_cast<unsigned long long>(k.prev_seq),
                  static_cast<unsigned long long>(t.seq),
                  k.lost_samples > 0 || t.seq == k.prev_seq + 1 ? "stream continued" : "new stream",
                  static_cast<unsigned long long>(k.lost_samples));
    fleet_event(t.spacecraft_id, 2, t.t, buf, now);
  } else if (k.resync) {
    add_log(2, "TLM " + w + "resynchronised: seq " + std::to_string(k.prev_seq) + " -> " + std::to_string(t.seq) +
                   " after " + std::to_string(kResyncSamples) + " consistent samples (stream silent before)");
  }
  for (const auto& tr : k.transitions) {
    char value[48];
    const int idx = point_index(tr.point);
    if (idx >= 0) show_with_unit(telemetry_points()[static_cast<std::size_t>(idx)], tr.value, value, sizeof value);
    else std::snprintf(value, sizeof value, "%.17g", tr.value);
    std::snprintf(buf, sizeof buf, "LIMIT %s%s %s -> %s value=%s (latched until ack)", w.c_str(), tr.point.c_str(),
                  to_string(tr.from_latched), to_string(tr.to_latched), value);
    add_log(severity(tr.to_latched) >= 2 ? 3 : 2, buf);
  }
}

// Every follower's samples go through its own row's checks (FleetView); the taken ones are
// recorded, and each follower's limit changes, rejections and rejoins are logged.
void Console::on_telemetry(const Telemetry& t, std::int64_t now) {
  if (!in_fleet(NotInFleet::kTelemetry, t.spacecraft_id)) return;
  const FleetTake k = fleet_.on_telemetry(t, now, limits_config_);
  if (k.row == nullptr) return;  // no room for another follower (counted in fleet().dropped())
  log_take(t, k, now);
  if (!k.taken) return;
  if (fleet_first_recv_ns_ == 0) fleet_first_recv_ns_ = now;
  record(recorder_.telemetry(t, now));
}

// Every spacecraft's events are kept, logged and recorded (a follower that goes SAFE says so in
// an event, whichever follower the detail view shows); another follower's carry its id.
void Console::on_event(const Event& e, std::int64_t now) {
  if (!in_fleet(NotInFleet::kEvent, e.spacecraft_id)) return;
  const std::string w = who(e.spacecraft_id);
  ++evt_count_;
  if (event_texts_.size() == kKeepEvents) event_texts_.pop_front();
  event_texts_.emplace_back(printable(w + e.text));  // the network's text: for the summary, escaped
  record(recorder_.event(e, now));
  char t[32];
  char buf[200];
  std::snprintf(buf, sizeof buf, "EVT t=%s %s%s", engineering(e.t, "s", t, sizeof t, 6), w.c_str(), e.text);
  add_log(e.severity, buf);
}

// Every follower's acks go to the leg of its own (VerificationTracker): a command to another
// follower, or to all, is verified per follower.
void Console::on_ack(const CommandAck& a, std::int64_t now) {
  if (!in_fleet(NotInFleet::kAck, a.spacecraft_id)) return;
  AckRejection why = AckRejection::kNone;
  const auto stage = static_cast<fd::Stage>(a.stage);
  const std::string w = who(a.spacecraft_id);
  char buf[200];
  if (!verification_.on_ack(a, now, &why)) {
    std::snprintf(buf, sizeof buf, "ACK-REJECTED %sid=%llu %s %s (%s)", w.c_str(), static_cast<unsigned long long>(a.cmd_id),
                  fd::to_string(static_cast<fd::CommandKind>(a.kind)), fd::to_string(stage), to_string(why));
    log_rejection(verification_.rejected(why), buf);
    return;
  }
  record(recorder_.ack(a, now));
  std::snprintf(buf, sizeof buf, "ACK %sid=%llu %s %s%s%s", w.c_str(), static_cast<unsigned long long>(a.cmd_id),
                fd::to_string(static_cast<fd::CommandKind>(a.kind)), fd::to_string(stage),
                a.text[0] ? ": " : "", a.text);
  const int sev = (stage == fd::Stage::kRejected || stage == fd::Stage::kFailed) ? 3 : 1;
  add_log(sev, buf);
}

void Console::check_fleet(std::int64_t now) {
  for (const auto id : fleet_.newly_lost(now)) {
    if (fleet_.rows().size() < 2) break;  // a single spacecraft: the stale marking says it
    const FleetRow* r = fleet_.row(id);
    char buf[80];
    std::snprintf(buf, sizeof buf, "FLEET sc %u LOST: no telemetry for %g s", id, opt_.lost_s);
    fleet_event(id, 3, r != nullptr ? r->latest.t : 0.0, buf, now);
  }
  for (const auto& to : verification_.check_timeouts(now, static_cast<std::int64_t>(opt_.command_timeout_s * 1e9))) {
    add_log(3, "ACK " + who(to.spacecraft_id) + "id=" + std::to_string(to.cmd_id) + " TIMED_OUT (no final stage in time)");
    record(recorder_.ack(timed_out_ack(to), now));  // the ground's verdict, recorded like a stage
  }
}

void Console::pump() {
  link_.poll([this](const Telemetry& t) { on_telemetry(t, now_ns()); },
             [this](const Event& e) { on_event(e, now_ns()); },
             [this](const CommandAck& a) { on_ack(a, now_ns()); });
  log_crl_reloads();
  log_partition_mismatches();
  check_fleet(now_ns());
}

void Console::log_partition_mismatches() {
  const PartitionMismatches& pm = link_.partition_mismatches();
  const std::uint64_t n = pm.telemetry + pm.events + pm.acks;
  if (n == mismatches_logged_) return;
  const bool first = mismatches_logged_ == 0;
  mismatches_logged_ = n;
  // Once at the first, then each thousand (the counts are exact in the summary).
  if (first || n / 1000 != (n - 1) / 1000) {
    add_log(3, "PARTITION-REFUSED " + std::to_string(n) + " samples claiming another spacecraft than their DDS partition's (" +
                   std::to_string(pm.telemetry) + " telemetry, " + std::to_string(pm.events) + " events, " +
                   std::to_string(pm.acks) + " acks)");
  }
}

void Console::log_crl_reloads() {
  if (link_.crl_reloads() != crl_reloads_logged_) {
    crl_reloads_logged_ = link_.crl_reloads();
    crl_down_logged_ = false;
    add_log(2, "LINK CRL file updated: DDS participant reopened, every fsw authenticates again (reload " +
                   std::to_string(crl_reloads_logged_) + ")");
  }
  if (link_.crl_reload_failures() != crl_failures_logged_) {
    crl_failures_logged_ = link_.crl_reload_failures();
    if (!crl_down_logged_) {  // once per outage: the retries each second are counted in the summary
      crl_down_logged_ = true;
      add_log(3, "LINK CRL file updated but the link cannot reopen (retried each second): " + link_.crl_reload_error());
    }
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
  if (first == "select") {
    std::uint32_t id = 0;
    *handled = true;
    if (!parse_spacecraft_id(rest, &id) || !fleet_.listed(id)) {
      *message = fleet_.expected().empty() ? "CMD-ERROR select: a spacecraft id " + spacecraft_id_range()
                                           : "CMD-ERROR select: a spacecraft id of --fleet";
      add_log(3, *message);
      return false;
    }
    opt_.spacecraft_id = id;  // the detail view shows that follower's own row from now on
    unseen_limits_ = LimitsMonitor(limits_config_.defs_for(id));
    *message = "SELECT sc " + std::to_string(id);
    add_log(1, *message);
    return true;
  }
  if (first.empty() || first[0] != '@') return true;
  if (first == "@all") {
    *target = fsw::interfaces::kBroadcastSpacecraftId;
  } else if (!parse_spacecraft_id(first.substr(1), target) || !fleet_.listed(*target)) {
    *handled = true;
    *message = fleet_.expected().empty() ? "CMD-ERROR address: @all or @K (K a spacecraft id " + spacecraft_id_range() + ")"
                                         : "CMD-ERROR address: @all or @K (K a spacecraft id of --fleet)";
    add_log(3, *message);
    return false;
  }
  *line = rest;
  return true;
}

// "ack POINT|all" clears the selected follower's latches, "@K ack ..." follower K's, "@all ack
// ..." every follower's.
std::string Console::acknowledge_limit(std::uint32_t target, const std::string& point) {
  bool ok = false;
  bool any_row = false;
  for (const auto& r : fleet_.rows()) {
    if (target != fsw::interfaces::kBroadcastSpacecraftId && r.id != target) continue;
    any_row = true;
    ok = fleet_.row(r.id)->limits.acknowledge(point) || ok;
  }
  if (!any_row) ok = unseen_limits_.acknowledge(point);
  const std::string scope = target == fsw::interfaces::kBroadcastSpacecraftId ? "all: " : who(target);
  const std::string m = ok ? "LIMIT-ACK " + scope + point : "LIMIT-ACK " + scope + "unknown point '" + point + "'";
  add_log(ok ? 1 : 3, m);
  return m;
}

std::string Console::execute(const std::string& line_in, bool* quit, std::int64_t now) {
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
    case ParsedLine::Type::kAckLimit:
      return acknowledge_limit(target, p.argument);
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
  // Who is to answer: the one follower addressed, or for a broadcast every follower not LOST
  // (with --fleet the rows are the listed ids only; one never heard has no row, is not waited for).
  std::vector<std::uint32_t> addressed;
  if (target == fsw::interfaces::kBroadcastSpacecraftId) {
    for (const auto& r : fleet_.rows()) {
      if (fleet_.health(r, now) != FleetHealth::kLost) addressed.push_back(r.id);
    }
    if (addressed.empty()) {
      const std::string m = "CMD-REFUSED @all: no live follower to answer it: " + line_in;
      add_log(3, m);
      return m;
    }
  } else {
    addressed.push_back(target);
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
  verification_.sent(p.cmd.cmd_id, line_in, now, static_cast<int>(p.cmd.kind), target, addressed);
  const std::string m = std::string(ok ? "SENT id=" : "SEND-FAILED id=") + std::to_string(p.cmd.cmd_id) + " " + line_in;
  add_log(ok ? 1 : 3, m);
  return m;
}

}  // namespace ground
