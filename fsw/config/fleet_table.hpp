// [fleet]: how many followers a SIL scenario flies and where they start. Read with the rest of
// the file by load_sil_scenario (SilScenario::fleet), for sim (the plant of every follower) and
// fsw (the PCO radius of its own follower, --spacecraft-id K). A file without [fleet] is the
// single follower of the paper (followers = 1).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "interfaces/fleet_size.hpp"

namespace fsw::config {

inline constexpr int kMaxFollowers = interfaces::kMaxFollowers;

// The keys of [fleet] (any other is refused by the unknown-key check, fsw/config/known_keys.hpp).
inline constexpr std::string_view kFleetKeys[] = {"followers", "placement", "keep_out_m",
                                                  "radii_m", "phases_deg", "hill_states"};

enum class Placement : std::uint8_t {
  kPco,       // one PCO of radius [fsw].rho0, follower k (1..N) at phase 2 pi (k-1)/N
  kNested,    // follower k on its own PCO radius radii_m[k-1], phase phases_deg[k-1] (default as kPco)
  kExplicit,  // follower k at hill_states[k-1] = [x, y, z, x', y', z'] in the leader's Hill frame (m, m/s)
};

struct FleetTable {
  bool in_file = false;                    // the file has a [fleet] table (else sim --followers decides)
  int followers = 1;                       // 1..kMaxFollowers
  Placement placement = Placement::kPco;
  double keep_out_m = 0.0;                 // a pair closer than this is an event (0: none)
  std::vector<double> radii_m;             // kNested: one per follower (> 0)
  std::vector<double> phases_deg;          // kNested, optional: one per follower
  std::vector<std::array<double, 6>> hill_states;  // kExplicit: one per follower
  // The PCO radius follower k (1-based) flies: radii_m[k-1] when given, else `common`.
  double rho0_of(int k, double common) const;
  // Phase of follower k (1-based) on its PCO, rad: 2 pi (k-1)/N unless phases_deg gives it.
  double phase_of(int k) const;
};

class TableReader;
// The [fleet] table through its reader (absent: one follower). Throws ConfigError naming the
// file, key, value and accepted range.
FleetTable parse_fleet(const TableReader& r);

}  // namespace fsw::config
