// Earth constants. GM and R_E are EGM96's; GM = 3.986004418e14 is the value that makes the
// formation-keeping paper's Eqs. (84)-(87) agree to every printed digit (see
// tests/paper/test_cho2013_initial_state.cpp); J2 is the paper's (text below Eq. 15).
#pragma once

namespace fsw::gnc::earth {

inline constexpr double kGM = 3.986004418e14;       // m^3/s^2
inline constexpr double kRadius = 6378136.3;         // m, mean equatorial radius (EGM96)
inline constexpr double kJ2 = 1.0826269e-3;          // Cho & Udwadia 2013, text of Eq. (15)

}  // namespace fsw::gnc::earth
