// [[faults]]: the faults the SIL plant injects into one follower over a window of mission time.
// Read with the rest of the file by load_sil_scenario (SilScenario::faults); the fsw reads the
// same file and ignores them (it only meets their effects). Each entry:
//   kind      "thruster_stuck_off": thruster `slot` delivers no force whatever is commanded
//             "thruster_stuck_on":  thruster `slot` delivers level x [thrusters].max_thrust
//                                   whatever is commanded (level in (0, 1])
//             "sensor_dropout":     the plant sends that follower no sensor packet
//             "sensor_bias":        `position_m` (leader's Hill frame x, y, z) is added to that
//                                   follower's measured relative position (see sim/app/fault_injector.hpp)
//   follower  1..[fleet].followers (the spacecraft id)
//   start     mission time, s (>= 0); the fault acts on every step whose time t has start <= t < end
//   end       optional, > start (absent: to the end of the run)
// Two faults overlap when their windows [start, end) intersect. Refused: overlapping faults of
// the same follower on the same thruster slot (stuck off and stuck on alike: one thruster cannot
// be both), and overlapping faults of the same follower and the same sensor kind. A dropout and
// a bias may overlap (a packet that is not sent carries no bias). At most kMaxFaults entries.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace fsw::config {

inline constexpr int kMaxFaults = 32;
// Largest |bias| per axis of sensor_bias: beyond it a relative-navigation solution is wrong, not
// biased (the carrier-phase DGPS of Cho & Udwadia 2013 is good to a few cm).
inline constexpr double kMaxSensorBiasM = 100.0;

// The keys of a [[faults]] entry (any other is refused by the unknown-key check).
inline constexpr std::string_view kFaultKeys[] = {"kind", "follower", "start", "end", "slot", "level", "position_m"};

enum class FaultKind : std::uint8_t { kThrusterStuckOff, kThrusterStuckOn, kSensorDropout, kSensorBias };

// "thruster_stuck_off", ... as the file spells it.
std::string_view fault_kind_name(FaultKind k);

struct FaultEntry {
  FaultKind kind = FaultKind::kSensorDropout;
  int follower = 1;
  double start = 0.0;                  // s
  std::optional<double> end;           // s; absent: to the end of the run
  int slot = -1;                       // thruster kinds: 0..kNumThrusters-1
  double level = 0.0;                  // thruster_stuck_on: fraction of max thrust
  std::array<double, 3> position_m{};  // sensor_bias: Hill frame, m
  bool is_thruster() const { return kind == FaultKind::kThrusterStuckOff || kind == FaultKind::kThrusterStuckOn; }
  bool active_at(double t) const { return t >= start && (!end || t < *end); }
};

// Throws ConfigError if a fault names a follower beyond `followers` (a --followers override
// smaller than the file's fleet).
void check_fault_followers(const std::string& file, const std::vector<FaultEntry>& faults, int followers);

}  // namespace fsw::config
