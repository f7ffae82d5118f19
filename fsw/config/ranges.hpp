// The accepted range of every scenario number with a physical meaning, and why (one place for
// each fact: the PCO radius, the Baumgarte gains and the reconfiguration size are the
// telecommand's limits, fsw/interfaces/telecommand.hpp, so a scenario cannot start the fsw where
// a telecommand could not put it). Every number that feeds a time product (rate x duration, stale_limit x period)
// is bounded so that the product stays far inside int64 nanoseconds.
#pragma once

#include <numbers>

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

// The heaviest vehicle of mass_range (kg): the 420 t of the ISS, rounded out.
inline constexpr double kMaxMassKg = 1e6;
// The PD add-on's gains (Cho & Udwadia 2013, Eq. 89: M q'' = ... + K_D e' + K_P e, e = q_ref - q;
// K_D in kg/s, K_P in kg/s^2, acting on the follower's mass m). A loop sampled every dt acts only
// on motion slower than its sampling: the damping rate K_D/m must stay below 2/dt (beyond it one
// held step of the damping force overshoots, the forward-Euler limit of e' = -(K_D/m) e), and the
// natural frequency sqrt(K_P/m) below the Nyquist frequency pi/dt. With the heaviest mass and the
// shortest period of this table (kMaxMassKg, 1/kMaxRateHz) these are the largest gains any
// scenario can use: K_D <= 2e9 kg/s, K_P <= 9.87e12 kg/s^2 (the paper's are 0.02 and 0.5). A
// larger value is a unit error and destabilises every follower the table admits.
inline constexpr double kMaxPdKd = 2.0 * kMaxMassKg * kMaxRateHz;
inline constexpr double kMaxPdKp = kMaxMassKg * (std::numbers::pi * kMaxRateHz) * (std::numbers::pi * kMaxRateHz);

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
Range pd_kd_range();           // kg/s, K_D of Eq. (89): [0, kMaxPdKd]
Range pd_kp_range();           // kg/s^2, K_P of Eq. (89): [0, kMaxPdKp]
Range reconfig_size_range();   // m, a_final of Eq. (11): the telecommand's reconfiguration size
Range manoeuvre_time_range();  // s, [0, kMaxManoeuvreTimeS]

}  // namespace fsw::config
