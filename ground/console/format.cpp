#include "console/format.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ground {

const char* engineering(double v, const char* unit, char* buf, std::size_t n, int digits) {
  if (n == 0) return buf;
  if (digits < 1) digits = 1;
  if (digits > 17) digits = 17;
  const char* sep = (unit != nullptr && unit[0] != '\0') ? " " : "";
  if (unit == nullptr) unit = "";
  if (std::isnan(v)) {
    std::snprintf(buf, n, "nan%s%s", sep, unit);
    return buf;
  }
  if (std::isinf(v)) {
    std::snprintf(buf, n, "%sinf%s%s", v < 0 ? "-" : "", sep, unit);
    return buf;
  }
  char num[48];  // sign, up to 17 + 2 digits, point, "e-324"
  std::size_t k = 0;
  if (v == 0.0) {  // -0 too
    num[k++] = '0';
    if (digits > 1) {
      num[k++] = '.';
      for (int i = 1; i < digits; ++i) num[k++] = '0';
    }
    num[k] = '\0';
    std::snprintf(buf, n, "%s%s%s", num, sep, unit);
    return buf;
  }
  // printf rounds correctly (also across a decade: 9.9996e-7 -> "1.000e-06"); the decimal
  // exponent it settles on is then split into a multiple of 3 and a shift of 0..2 digits.
  char sci[40];
  std::snprintf(sci, sizeof sci, "%.*e", digits - 1, std::fabs(v));
  char mant[20];
  int nd = 0;
  const char* p = sci;
  for (; *p != '\0' && *p != 'e'; ++p) {
    if (*p >= '0' && *p <= '9') mant[nd++] = *p;
  }
  const int x = (*p == 'e') ? std::atoi(p + 1) : 0;
  const int e = (x >= 0 ? x / 3 : -((-x + 2) / 3)) * 3;  // floor to a multiple of 3
  const int shift = x - e;                                  // 0, 1 or 2
  if (v < 0) num[k++] = '-';
  const int before = shift + 1;  // digits before the point
  for (int i = 0; i < before; ++i) num[k++] = i < nd ? mant[i] : '0';
  if (nd > before) {
    num[k++] = '.';
    for (int i = before; i < nd; ++i) num[k++] = mant[i];
  }
  num[k] = '\0';
  if (e != 0) {
    std::snprintf(buf, n, "%se%d%s%s", num, e, sep, unit);
  } else {
    std::snprintf(buf, n, "%s%s%s", num, sep, unit);
  }
  return buf;
}

}  // namespace ground
