// The followers' initial states of a fleet scenario ([fleet], fsw/config/fleet_table.hpp), in
// the leader's Hill frame of Eq. (16) (x radial, y along-track, z orbit normal):
//   PCO of radius rho at phase phi (Cho & Udwadia 2013, Eq. 34: |(y, z)| = rho, 2x = z), the
//   phase-0 state of Eq. (85) (corrected) rotated along the circle:
//     x = rho/2 sin phi,  y = rho cos phi,  z = rho sin phi,
//     x' = rho n/2 cos phi,  y' = -rho n sin phi,  z' = rho n cos phi,
//   plus the paper's sensor errors of Eq. (86); or an explicit Hill state.
// Follower 1 at phase 0 on the paper's radius is the paper's follower exactly (Eqs. 85-88); every
// other follower starts with its body z axis on the leader's centre and the line of sight's rate.
#pragma once

#include <cstdint>

#include "config/fleet_table.hpp"
#include "plant/plant.hpp"
#include "reference/cho2013_scenario.hpp"

namespace fsw::sim {

// Follower k's sensor-noise seed: the scenario seed for follower 1 (so a single-follower run is
// unchanged), else drawn from (seed, k) by std::seed_seq -- adding a follower never changes the
// others' noise.
std::uint64_t follower_seed(std::uint64_t seed, int id);

// Initial plant state of follower k (1-based) of the fleet.
PlantState follower_initial_state(const Cho2013Scenario& paper, const config::FleetTable& fleet, int k);

// The Hill state (x, x') of a PCO point of radius rho at phase phi, mean motion n (above).
void pco_hill_state(double rho, double phi, double n, gnc::Vec3* x, gnc::Vec3* xd);

}  // namespace fsw::sim
