#include "app/status_check.hpp"

#include <cmath>
#include <cstdio>

#include "config/scenario.hpp"
#include "gnc/common/status.hpp"
#include "interfaces/modes.hpp"

namespace fsw::sim {
namespace {

// Far beyond any value of this domain's status fields (errors in m and deg, forces in N,
// torques in N m, RECONFIG thrusts and counts): only a forgery or a corruption is larger.
constexpr double kMaxMagnitude = 1e9;
// A cycle longer than the longest step the plant may wait for would never have been in time.
constexpr std::int64_t kMaxComputeNs = config::kMaxStepTimeoutMs * 1000000;

bool physical(double v) { return std::isfinite(v) && std::fabs(v) <= kMaxMagnitude; }

template <std::size_t N>
bool physical(const double (&v)[N]) {
  for (double x : v) {
    if (!physical(x)) return false;
  }
  return true;
}

bool counters_valid(const formation_fsw_status_t& st) {
  for (std::int32_t c : {st.sensor_accepted, st.sensor_rejected, st.gnc_failures, st.saturations, st.can_tx_errors,
                         st.overruns, st.mode_changes, st.rx_errors}) {
    if (c < 0) return false;
  }
  return true;
}

}  // namespace

const char* to_key(StatusRefusal r) {
  switch (r) {
    case StatusRefusal::kInvalid: return "invalid";
    case StatusRefusal::kAhead: return "ahead";
    case StatusRefusal::kStale: return "stale";
    case StatusRefusal::kDuplicate: return "duplicate";
    case StatusRefusal::kNoCommandSet: return "no_command_set";
    case StatusRefusal::kLost: return "lost";
    case StatusRefusal::kMalformed: return "malformed";
    case StatusRefusal::kOverflow: return "overflow";
    case StatusRefusal::kCount: break;
  }
  return "unknown";
}

std::int64_t StatusRefusals::total() const {
  std::int64_t t = 0;
  for (std::int64_t v : n) t += v;
  return t;
}

nlohmann::json StatusRefusals::json() const {
  nlohmann::json j;
  j["total"] = total();
  for (std::size_t i = 0; i < n.size(); ++i) j[to_key(static_cast<StatusRefusal>(i))] = n[i];
  return j;
}

std::string StatusRefusals::line() const {
  std::string s;
  for (std::size_t i = 0; i < n.size(); ++i) {
    char item[64];
    std::snprintf(item, sizeof item, "%s%s %lld", i == 0 ? "" : ", ", to_key(static_cast<StatusRefusal>(i)),
                  static_cast<long long>(n[i]));
    s += item;
  }
  return s;
}

bool status_fields_valid(const formation_fsw_status_t& st, double dt) {
  // The fsw echoes the packet's t, which the plant computed as exactly this (sensor_packet()).
  if (!std::isfinite(st.t) || st.t != static_cast<double>(st.step) * dt) return false;
  if (st.mode < 0 || !interfaces::is_valid_mode_code(static_cast<std::uint64_t>(st.mode))) return false;
  if (st.gnc_status < 0 || st.gnc_status > static_cast<std::int8_t>(gnc::Status::kNoSolution)) return false;
  if (!physical(st.force_eci) || !physical(st.torque_body) || !physical(st.e1) || !physical(st.e2) ||
      !physical(st.e3_deg) || !physical(st.e4)) {
    return false;
  }
  return st.compute_ns >= 0 && st.compute_ns <= kMaxComputeNs && counters_valid(st);
}

std::optional<StatusRefusal> judge_status(const formation_fsw_status_t& st, double dt, std::int64_t current,
                                          const StatusSlot& slot) {
  if (!status_fields_valid(st, dt)) return StatusRefusal::kInvalid;
  if (st.step > current) return StatusRefusal::kAhead;
  if (!slot.open || slot.step != st.step) return StatusRefusal::kStale;
  if (slot.status_in) return StatusRefusal::kDuplicate;
  if (!slot.command_set) return StatusRefusal::kNoCommandSet;
  return std::nullopt;
}

}  // namespace fsw::sim
