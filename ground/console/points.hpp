// The telemetry points the console shows, limits, records and plots: one table, so the
// dashboard, the limits file, the CSV columns and the report always agree on names and units.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "link/ground_link.hpp"

namespace ground {

// How a point's value is shown to the operator (the recording always keeps the full value).
enum class Show {
  kQuantity,  // a measured or commanded quantity: engineering notation with its unit
  kCount,     // a counter, code or sequence number: the integer as it is
  kMode,      // the flight mode: its name (fsw::interfaces::mode_name)
};

struct Point {
  std::string name;
  std::string unit;  // of the recorded value (CSV column); see show() for what is displayed
  double (*get)(const Telemetry&);
  Show show = Show::kQuantity;
  int digits = 4;  // significant digits shown for a quantity
};

const std::vector<Point>& telemetry_points();
// Index of the named point, or -1.
int point_index(const std::string& name);

// The value v of point p as the operator sees it, without its unit: "500.0e-9", "KEEP", "12".
// The unit to print next to it is show_unit(p): the SI unit, so that a prefix and an exponent
// never meet (a thrust recorded in mN is shown as "12.50e-3 N", a cycle time in us as
// "85.20e-6 s"). Returns buf (n bytes, NUL-terminated).
const char* show_value(const Point& p, double v, char* buf, std::size_t n);
const char* show_unit(const Point& p);
// Value and unit together ("500.0e-9 m", "KEEP", "12"): headless output and log lines.
const char* show_with_unit(const Point& p, double v, char* buf, std::size_t n);

}  // namespace ground
