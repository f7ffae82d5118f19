#include "config/ranges.hpp"

#include "interfaces/telecommand.hpp"

namespace fsw::config {

Range rate_range() { return closed(kMinRateHz, kMaxRateHz); }

Range stale_limit_range() { return closed(1.0, kMaxStaleTicks); }

// From a 10 g chip satellite to the 420 t of the ISS, rounded out: Cho & Udwadia's follower
// is 6.5 kg, Yoshimura's vehicle 200 kg. A mass outside it is a unit error (g for kg, ...).
Range mass_range() { return closed(1e-2, kMaxMassKg); }

// A 10 g, 1 cm chip satellite has about 1e-6 kg m^2; the ISS about 1e8 kg m^2 (rounded out).
Range inertia_range() { return closed(1e-6, 1e9); }

Range moment_arm_range() { return open_closed(0.0, kMaxMomentArmM); }
Range negative_moment_arm_range() { return Range{-kMaxMomentArmM, 0.0, false, true}; }

Range pco_radius_range() {
  const interfaces::CommandLimits lim{};
  return closed(lim.rho0_min_m, lim.rho0_max_m);
}

Range baumgarte_gain_range() {
  const interfaces::CommandLimits lim{};
  return closed(lim.gain_min, lim.gain_max);
}

Range pd_kd_range() { return closed(0.0, kMaxPdKd); }

Range pd_kp_range() { return closed(0.0, kMaxPdKp); }

Range reconfig_size_range() {
  const interfaces::CommandLimits lim{};
  return closed(lim.reconfig_size_min_m, lim.reconfig_size_max_m);
}

Range manoeuvre_time_range() { return closed(0.0, kMaxManoeuvreTimeS); }

}  // namespace fsw::config
