// [fleet]: how many followers a SIL scenario flies and where they start. Read by sim (the plant
// of every follower) and by fsw (the PCO radius of its own follower, --spacecraft-id K). A file
// without [fleet] is the single follower of the paper (followers = 1).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fsw::config {

inline constexpr int kMaxFollowers = 32;

enum class Placement : std::uint8_t {
  kPco,       // one PCO of radius [fsw].rho0, follower k (1..N) at phase 2 pi (k-1)/N
  kNested,    // follower k on its own PCO radius radii_m[k-1], phase phases_deg[k-1] (default as kPco)
  kExplicit,  // follower k at hill_states[k-1] = [x, y, z, x', y', z'] in the leader's Hill frame (m, m/s)
};

struct FleetTable {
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

// The [fleet] table of a scenario file (absent: one follower). Throws ConfigError naming the
// file, key, value and accepted range.
FleetTable load_fleet_table(const std::string& path);

}  // namespace fsw::config
