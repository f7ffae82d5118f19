// The telemetry points the console shows, limits, records and plots: one table, so the
// dashboard, the limits file, the CSV columns and the report always agree on names and units.
#pragma once

#include <string>
#include <vector>

#include "link/ground_link.hpp"

namespace ground {

struct Point {
  std::string name;
  std::string unit;
  double (*get)(const Telemetry&);
  int precision;  // digits after the point on the dashboard
};

const std::vector<Point>& telemetry_points();
// Index of the named point, or -1.
int point_index(const std::string& name);

}  // namespace ground
