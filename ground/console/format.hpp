// How the console shows a number to an operator: engineering notation, so that a 5e-7 m error
// reads "500.0e-9 m" rather than "0.0000 m". Pure, no allocation, no locale.
#pragma once

#include <cstddef>

namespace ground {

// Writes v as mantissa, exponent and unit into buf (at most n bytes, always NUL-terminated when
// n > 0) and returns buf. The mantissa has `digits` significant digits (clamped to [1, 17]) and
// 1 <= |mantissa| < 1000 after rounding; the exponent is a multiple of 3 and left out when it is
// 0. unit (nullptr or "" for none) follows after one space. Examples with digits = 4:
//   5e-7, "m"      -> "500.0e-9 m"       -3.2168e-6, "m" -> "-3.217e-6 m"
//   999.96e-9, "m" -> "1.000e-6 m"       12.346, "s"     -> "12.35 s"
//   0, "m"         -> "0.000 m"          1e300, ""       -> "1.000e300"
//   NaN, "m"       -> "nan m"            -inf, "N"       -> "-inf N"
const char* engineering(double v, const char* unit, char* buf, std::size_t n, int digits = 4);

}  // namespace ground
