#include "console/fleet_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/dds/telecommand.hpp"

namespace ground {

const char* to_string(FleetHealth h) {
  switch (h) {
    case FleetHealth::kLive: return "LIVE";
    case FleetHealth::kStale: return "STALE";
    case FleetHealth::kLost: return "LOST";
  }
  return "?";
}

const char* to_string(TelemetryRejection r) {
  switch (r) {
    case TelemetryRejection::kNone: return "none";
    case TelemetryRejection::kJumpAhead: return "jump_ahead";
    case TelemetryRejection::kBackwards: return "backwards";
    case TelemetryRejection::kDuplicate: return "duplicate";
    case TelemetryRejection::kUnconfirmed: return "unconfirmed";
    case TelemetryRejection::kCount: break;
  }
  return "?";
}

std::uint64_t FleetRow::rejected_total() const {
  std::uint64_t n = 0;
  for (const auto c : rejected) n += c;
  return n;
}

TelemetryRejection FleetView::check_sequence(FleetRow* r, const Telemetry& t, std::int64_t now, bool lost,
                                             bool* resync) const {
  *resync = false;
  const std::uint64_t last = r->latest.seq;
  TelemetryRejection why = TelemetryRejection::kNone;
  if (t.seq == last) why = TelemetryRejection::kDuplicate;
  else if (t.seq < last) why = TelemetryRejection::kBackwards;
  else if (t.seq - last > kSeqWindow) why = TelemetryRejection::kJumpAhead;
  else if (lost) why = TelemetryRejection::kUnconfirmed;  // the next seq, but after an outage
  if (why == TelemetryRejection::kNone) {
    r->candidate_run = 0;
    return why;
  }
  const bool follows = r->candidate_run > 0 && t.seq > r->candidate_seq && t.seq - r->candidate_seq <= kSeqWindow;
  r->candidate_run = follows ? r->candidate_run + 1 : 1;
  r->candidate_seq = t.seq;
  const bool silent = static_cast<double>(now - r->recv_ns) > stale_ns_;
  if (r->candidate_run >= kResyncSamples && silent) {
    r->candidate_run = 0;
    *resync = true;
    return TelemetryRejection::kNone;
  }
  return why;
}

void FleetView::add_silence(std::int64_t silence_ns, std::int64_t* stale_ns, std::int64_t* lost_ns) const {
  const auto s = static_cast<double>(silence_ns);
  if (s > stale_ns_) *stale_ns += static_cast<std::int64_t>(std::min(s, lost_ns_) - stale_ns_);
  if (s > lost_ns_) *lost_ns += static_cast<std::int64_t>(s - lost_ns_);
}

void FleetView::silence(const FleetRow& r, std::int64_t now, std::int64_t* stale_ns, std::int64_t* lost_ns) const {
  *stale_ns = r.stale_ns;
  *lost_ns = r.lost_ns;
  add_silence(now - r.recv_ns, stale_ns, lost_ns);
}

FleetTake FleetView::on_telemetry(const Telemetry& t, std::int64_t now, const LimitsConfig& limits) {
  FleetTake out;
  if (!listed(t.spacecraft_id)) return out;  // not in the expected fleet (the console counts it)
  auto it = std::lower_bound(rows_.begin(), rows_.end(), t.spacecraft_id,
                             [](const FleetRow& r, std::uint32_t id) { return r.id < id; });
  if (it == rows_.end() || it->id != t.spacecraft_id) {
    if (rows_.size() >= kMaxSpacecraft) {
      ++dropped_;
      return out;
    }
    FleetRow r;
    r.id = t.spacecraft_id;
    r.limits = LimitsMonitor(limits.defs_for(r.id));
    it = rows_.insert(it, std::move(r));
    out.first = true;  // the first sample (a late joiner's too) is taken as it is
  }
  FleetRow& r = *it;
  out.row = &r;
  out.prev_seq = r.latest.seq;
  if (!out.first) {
    // LOST as newly_lost() reports it: silent for lost_s once its run was under way.
    const bool lost = r.latest.step > 0 && static_cast<double>(now - r.recv_ns) > lost_ns_;
    out.rejected = check_sequence(&r, t, now, lost, &out.resync);
    if (out.rejected != TelemetryRejection::kNone) {
      ++r.rejected[static_cast<std::size_t>(out.rejected)];
      return out;
    }
    out.silence_ns = now - r.recv_ns;
    add_silence(out.silence_ns, &r.stale_ns, &r.lost_ns);
    out.rejoined = lost;
    if (out.rejoined) {
      ++r.rejoins;
      if (!r.lost_reported) ++r.times_lost;  // LOST and back between two looks at the fleet
    }
    if (out.resync) ++r.resyncs;
    // Missing seqs are counted when the stream continues (a rejoin on the old stream counts the
    // outage's and the held samples'); a new stream's seqs say nothing about what was missed.
    if (t.seq > r.latest.seq + 1 && t.seq - r.latest.seq <= kSeqWindow &&
        (!out.resync || out.rejoined)) {
      out.lost_samples = t.seq - r.latest.seq - 1;
      r.gaps += out.lost_samples;
    }
  } else {
    r.first_recv_ns = now;
  }
  out.taken = true;
  r.latest = t;
  r.recv_ns = now;
  ++r.samples;
  r.lost_reported = false;
  // stamp_ns is the flight CLOCK_MONOTONIC: comparable on the same host only (the SIL).
  r.latency.add(now - t.stamp_ns);
  out.transitions = r.limits.update(t);
  r.limit_violations += out.transitions.size();
  return out;
}

void FleetView::configure(const LimitsConfig& limits) {
  for (auto& r : rows_) r.limits = LimitsMonitor(limits.defs_for(r.id));
}

bool FleetView::listed(std::uint32_t id) const {
  return expected_.empty() || std::binary_search(expected_.begin(), expected_.end(), id);
}

std::vector<std::uint32_t> FleetView::not_heard() const {
  std::vector<std::uint32_t> out;
  for (const auto id : expected_) {
    if (row(id) == nullptr) out.push_back(id);
  }
  return out;
}

std::string FleetView::not_heard_text(std::uint32_t id) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "sc %-3u NOT HEARD (listed in --fleet, no telemetry yet)", id);
  return buf;
}

FleetHealth FleetView::health(const FleetRow& r, std::int64_t now) const {
  const auto age = static_cast<double>(now - r.recv_ns);
  if (age > lost_ns_) return FleetHealth::kLost;
  if (age > stale_ns_) return FleetHealth::kStale;
  return FleetHealth::kLive;
}

std::vector<std::uint32_t> FleetView::newly_lost(std::int64_t now) {
  std::vector<std::uint32_t> out;
  for (auto& r : rows_) {
    // Only once its run is under way (a sample past step 0): before the plant starts, every fsw
    // is silent by design.
    if (!r.lost_reported && r.latest.step > 0 && health(r, now) == FleetHealth::kLost) {
      r.lost_reported = true;
      ++r.times_lost;
      out.push_back(r.id);
    }
  }
  return out;
}

const FleetRow* FleetView::row(std::uint32_t id) const {
  for (const auto& r : rows_) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

FleetRow* FleetView::row(std::uint32_t id) {
  for (auto& r : rows_) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

std::string FleetView::row_text(const FleetRow& r, std::int64_t now) const {
  const auto& t = r.latest;
  const double thrust = std::sqrt(t.force_eci[0] * t.force_eci[0] + t.force_eci[1] * t.force_eci[1] +
                                  t.force_eci[2] * t.force_eci[2]);
  int worst = 0;
  for (const auto& s : r.limits.status()) worst = std::max(worst, severity(s.latched));
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "sc %-3u %-8s e1 %+.2e m  e2 %+.2e m  e3 %.2e deg  |F| %.2e N  %-6s %-5s age %.1f s  lost %llu%s",
                r.id, fsw::interfaces::mode_name(static_cast<fsw::io::dds::Mode>(t.mode)), t.e1, t.e2, t.e3_deg,
                thrust, worst == 0 ? "ok" : (worst == 1 ? "YELLOW" : "RED"), to_string(health(r, now)),
                static_cast<double>(now - r.recv_ns) / 1e9, static_cast<unsigned long long>(r.gaps),
                r.rejoins > 0 ? "  rejoined" : "");
  return buf;
}

}  // namespace ground
