// Numbers of Yoshimura 2018, Section 4 and Table 1, as the paper prints them: what the tests
// compare against. The programs take them from sim/scenarios/yoshimura2018_case*_sil.toml
// (sim/reconfig_reference/scenarios.hpp); test_scenario_cases.cpp checks the files agree.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "gnc/common/earth.hpp"
#include "gnc/common/types.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "reconfig_reference/scenarios.hpp"  // deg2rad, rad2deg

namespace reconfig_sim {

inline constexpr double kOmega = 6.313e-4;  // rad/s, leader orbital rate (Sec. 4)
inline constexpr double kXi = 347.3;        // m, initial radial position at t = 0 (Sec. 4)
inline constexpr double kYi = -3939.2;      // m, initial along-track position (Sec. 4)
inline constexpr double kAi = 2000.0;       // m, initial orbit size as stated (Sec. 4)
inline constexpr double kAf = 1000.0;       // m, target orbit size (Sec. 4)
inline constexpr double kMass = 200.0;      // kg (Sec. 4)
inline constexpr double kJz = 60.0;         // kg m^2 (Sec. 4)
inline constexpr double kBeta1 = 0.5;       // m (Sec. 4)
inline constexpr double kBeta2 = -0.5;      // m (Sec. 4)

// Leader orbit radius (not given in the paper): R = (mu / Omega^2)^(1/3), about 10 000 km.
inline double leader_radius() {
  return std::cbrt(fsw::gnc::earth::kGM / (kOmega * kOmega));
}

// Physical initial state [x, y, xdot, ydot] at t = 0 on the leader-centred ellipse
// (b = d = 0 in Eqs. 12-13: ydot = -2 Omega x, xdot = Omega y / 2). With the printed (rounded)
// position the size of Eq. (11) is 1999.985 m rather than exactly 2000 m.
inline fsw::gnc::Vec4 initial_physical_state() {
  return fsw::gnc::reconfiguration::centred_ellipse_state(kOmega, kXi, kYi);
}

struct PaperCase {
  int id;
  double psi_offset_deg;   // Sec. 4
  double t0;               // s, Sec. 4
  double tf;               // s, Sec. 4
  double table_dt;         // s, Table 1 manoeuvre duration
  double table_J;          // m^2/s^3, Table 1 cost (see docs: not Eq. 41 over [t0, tf])
  double table_bound_est;  // deg, Table 1 estimated maximum bound (Eq. 79)
  double table_bound_exact;  // deg, Table 1 exact maximum bound
};

inline constexpr std::array<PaperCase, 3> kCases{{
    {1, 0.0, 7036.0, 18396.0, 11360.0, 2.50e-5, 34.4, 35.2},
    {2, -30.0, 8734.0, 16699.0, 7965.0, 6.77e-5, 48.0, 50.8},
    {3, 0.0, 7036.0, 28348.0, 21312.0, 1.06e-5, 32.2, 32.4},
}};

}  // namespace reconfig_sim
