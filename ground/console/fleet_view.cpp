#include "console/fleet_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "console/console.hpp"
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

bool FleetView::on_telemetry(const Telemetry& t, std::int64_t now, const LimitsMonitor& limits_template) {
  auto it = std::lower_bound(rows_.begin(), rows_.end(), t.spacecraft_id,
                             [](const FleetRow& r, std::uint32_t id) { return r.id < id; });
  if (it == rows_.end() || it->id != t.spacecraft_id) {
    if (rows_.size() >= kMaxSpacecraft) {
      ++dropped_;
      return false;
    }
    FleetRow r;
    r.id = t.spacecraft_id;
    for (const auto& d : limits_template.defs()) r.limits.add(d);
    it = rows_.insert(it, std::move(r));
  } else if (t.seq <= it->latest.seq || t.seq - it->latest.seq > Console::kSeqWindow) {
    ++it->rejected;
    return false;
  }
  it->latest = t;
  it->recv_ns = now;
  ++it->samples;
  it->lost_reported = false;
  (void)it->limits.update(t);
  return true;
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

std::string FleetView::row_text(const FleetRow& r, std::int64_t now) const {
  const auto& t = r.latest;
  const double thrust = std::sqrt(t.force_eci[0] * t.force_eci[0] + t.force_eci[1] * t.force_eci[1] +
                                  t.force_eci[2] * t.force_eci[2]);
  int worst = 0;
  for (const auto& s : r.limits.status()) worst = std::max(worst, severity(s.latched));
  char buf[200];
  std::snprintf(buf, sizeof buf, "sc %-3u %-8s e1 %+.2e m  e2 %+.2e m  e3 %.2e deg  |F| %.2e N  %-6s %-5s age %.1f s",
                r.id, fsw::interfaces::mode_name(static_cast<fsw::io::dds::Mode>(t.mode)), t.e1, t.e2, t.e3_deg,
                thrust, worst == 0 ? "ok" : (worst == 1 ? "YELLOW" : "RED"), to_string(health(r, now)),
                static_cast<double>(now - r.recv_ns) / 1e9);
  return buf;
}

}  // namespace ground
