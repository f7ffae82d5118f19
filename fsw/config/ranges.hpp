// The accepted range of every scenario number with a physical meaning, and why (one place for
// each fact: the PCO radius and the Baumgarte gains are the telecommand's limits,
// fsw/interfaces/telecommand.hpp, so a scenario cannot start the fsw where a telecommand could
// not put it). Every number that feeds a time product (rate x duration, stale_limit x period)
// is bounded so that the product stays far inside int64 nanoseconds.
#pragma once

#include "config/table_reader.hpp"

namespace fsw::config {

// Lowest control / lockstep rate: a base period of at most 10 s. The laws are continuous
// (Cho & Udwadia 2013, Yoshimura 2018) and the fsw holds each command for a period; 10 s is
// 1/600 of the paper's 6052 s leader orbit, beyond that the held command is no longer the law.
// It also bounds every wait of the executive and the lockstep loop (a stop is seen at once).
inline constexpr double kMinRateHz = 0.1;
// Longest time without a sensor packet before SAFE ([fsw].stale_limit / rate): 1 h, so that
// stale_limit x base period (ns) stays below 3.6e12 and cannot overflow.
inline constexpr double kMaxStaleTimeS = 3600.0;
// stale_limit itself: 1 h at the highest rate (kMaxRateHz); with a lower rate the cross check
// of stale_limit / rate applies (fsw/app/fsw_config.cpp).
inline constexpr double kMaxStaleTicks = kMaxStaleTimeS * kMaxRateHz;
// Manoeuvre times t0, tf and the reconfiguration --start-t: at most 1e7 s (116 days, more than
// the kMaxDurationPeriods = 1000 orbits of the longest run).
inline constexpr double kMaxManoeuvreTimeS = 1e7;

Range rate_range();          // [kMinRateHz, kMaxRateHz]
Range stale_limit_range();   // [1, kMaxStaleTicks]
Range mass_range();          // kg
Range inertia_range();       // kg m^2 (principal moments, J0 of Eq. 19, Jz of Eq. 31)
// A thruster's lever arm about the centre of mass, m: within a vehicle of at most 100 m.
inline constexpr double kMaxMomentArmM = 100.0;
Range moment_arm_range();    // m, beta1 of Eq. (34): (0, kMaxMomentArmM]
Range negative_moment_arm_range();  // m, beta2 of Eq. (34): [-kMaxMomentArmM, 0)
Range pco_radius_range();    // m, rho0 (scenario, paper file, [fleet].radii_m)
Range baumgarte_gain_range();  // alpha, beta of Eqs. (8)-(9)
Range manoeuvre_time_range();  // s, [0, kMaxManoeuvreTimeS]

}  // namespace fsw::config
