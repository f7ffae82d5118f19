#include "console/points.hpp"

namespace ground {

namespace {
template <int I> double force(const Telemetry& t) { return t.force_eci[I]; }
template <int I> double torque(const Telemetry& t) { return t.torque_body[I]; }
template <int I> double sep(const Telemetry& t) { return t.separation[I]; }
template <int I> double thr(const Telemetry& t) { return t.thrust_n[I] * 1e3; }

std::vector<Point> make_points() {
  std::vector<Point> p = {
      {"seq", "", [](const Telemetry& t) { return static_cast<double>(t.seq); }, 0},
      {"step", "", [](const Telemetry& t) { return static_cast<double>(t.step); }, 0},
      {"t", "s", [](const Telemetry& t) { return t.t; }, 1},
      {"mode", "", [](const Telemetry& t) { return static_cast<double>(t.mode); }, 0},
      {"gnc_status", "", [](const Telemetry& t) { return static_cast<double>(t.gnc_status); }, 0},
      {"e1", "m", [](const Telemetry& t) { return t.e1; }, 4},
      {"e2", "m", [](const Telemetry& t) { return t.e2; }, 4},
      {"e3_deg", "deg", [](const Telemetry& t) { return t.e3_deg; }, 5},
      {"e4", "", [](const Telemetry& t) { return t.e4; }, 9},
      {"force_x", "N", force<0>, 6}, {"force_y", "N", force<1>, 6}, {"force_z", "N", force<2>, 6},
      {"torque_x", "N m", torque<0>, 8}, {"torque_y", "N m", torque<1>, 8}, {"torque_z", "N m", torque<2>, 8},
      {"separation_x", "", sep<0>, 6}, {"separation_y", "", sep<1>, 6}, {"separation_z", "", sep<2>, 6},
      {"separation_rank", "", [](const Telemetry& t) { return static_cast<double>(t.separation_rank); }, 0},
      {"thr0", "mN", thr<0>, 4}, {"thr1", "mN", thr<1>, 4}, {"thr2", "mN", thr<2>, 4},
      {"thr3", "mN", thr<3>, 4}, {"thr4", "mN", thr<4>, 4}, {"thr5", "mN", thr<5>, 4},
      {"thr6", "mN", thr<6>, 4}, {"thr7", "mN", thr<7>, 4}, {"thr8", "mN", thr<8>, 4},
      {"thr9", "mN", thr<9>, 4}, {"thr10", "mN", thr<10>, 4}, {"thr11", "mN", thr<11>, 4},
      {"rho0", "m", [](const Telemetry& t) { return t.rho0; }, 1},
      {"alpha", "", [](const Telemetry& t) { return t.alpha; }, 5},
      {"beta", "", [](const Telemetry& t) { return t.beta; }, 5},
      {"sensor_accepted", "", [](const Telemetry& t) { return static_cast<double>(t.sensor_accepted); }, 0},
      {"sensor_rejected", "", [](const Telemetry& t) { return static_cast<double>(t.sensor_rejected); }, 0},
      {"stale_ticks", "", [](const Telemetry& t) { return static_cast<double>(t.stale_ticks); }, 0},
      {"gnc_failures", "", [](const Telemetry& t) { return static_cast<double>(t.gnc_failures); }, 0},
      {"saturations", "", [](const Telemetry& t) { return static_cast<double>(t.saturations); }, 0},
      {"can_tx_errors", "", [](const Telemetry& t) { return static_cast<double>(t.can_tx_errors); }, 0},
      {"rx_errors", "", [](const Telemetry& t) { return static_cast<double>(t.rx_errors); }, 0},
      {"mode_changes", "", [](const Telemetry& t) { return static_cast<double>(t.mode_changes); }, 0},
      {"overruns", "", [](const Telemetry& t) { return static_cast<double>(t.overruns); }, 0},
      {"slips", "", [](const Telemetry& t) { return static_cast<double>(t.slips); }, 0},
      {"cycle_last_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_last_ns) / 1e3; }, 1},
      {"cycle_max_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_max_ns) / 1e3; }, 1},
      {"telemetry_dropped", "", [](const Telemetry& t) { return static_cast<double>(t.telemetry_dropped); }, 0},
      {"commands_accepted", "", [](const Telemetry& t) { return static_cast<double>(t.commands_accepted); }, 0},
      {"commands_rejected", "", [](const Telemetry& t) { return static_cast<double>(t.commands_rejected); }, 0},
  };
  return p;
}
}  // namespace

const std::vector<Point>& telemetry_points() {
  static const std::vector<Point> points = make_points();
  return points;
}

int point_index(const std::string& name) {
  const auto& p = telemetry_points();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace ground
