// Angles: the one definition of pi and of wrapping an angle into (-pi, pi].
#pragma once

#include <cmath>
#include <numbers>

namespace fsw::gnc {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegPerRad = 180.0 / kPi;

// a wrapped into (-pi, pi] (std::remainder gives [-pi, pi]; -pi is mapped to +pi).
inline double wrap_pi(double a) {
  const double w = std::remainder(a, 2.0 * kPi);
  return w <= -kPi ? w + 2.0 * kPi : w;
}

}  // namespace fsw::gnc
