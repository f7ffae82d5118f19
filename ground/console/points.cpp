#include "console/points.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "console/format.hpp"
#include "interfaces/modes.hpp"

namespace ground {

namespace {
template <int I> double force(const Telemetry& t) { return t.force_eci[I]; }
template <int I> double torque(const Telemetry& t) { return t.torque_body[I]; }
template <int I> double sep(const Telemetry& t) { return t.separation[I]; }
template <int I> double thr(const Telemetry& t) { return t.thrust_n[I] * 1e3; }

std::vector<Point> make_points() {
  std::vector<Point> p = {
      {"seq", "", [](const Telemetry& t) { return static_cast<double>(t.seq); }, Show::kCount},
      {"step", "", [](const Telemetry& t) { return static_cast<double>(t.step); }, Show::kCount},
      {"t", "s", [](const Telemetry& t) { return t.t; }, Show::kQuantity, 6},
      {"mode", "", [](const Telemetry& t) { return static_cast<double>(t.mode); }, Show::kMode},
      {"gnc_status", "", [](const Telemetry& t) { return static_cast<double>(t.gnc_status); }, Show::kCount},
      {"e1", "m", [](const Telemetry& t) { return t.e1; }, Show::kQuantity},
      {"e2", "m", [](const Telemetry& t) { return t.e2; }, Show::kQuantity},
      {"e3_deg", "deg", [](const Telemetry& t) { return t.e3_deg; }, Show::kQuantity},
      {"e4", "", [](const Telemetry& t) { return t.e4; }, Show::kQuantity},
      {"force_x", "N", force<0>, Show::kQuantity}, {"force_y", "N", force<1>, Show::kQuantity}, {"force_z", "N", force<2>, Show::kQuantity},
      {"torque_x", "N m", torque<0>, Show::kQuantity}, {"torque_y", "N m", torque<1>, Show::kQuantity}, {"torque_z", "N m", torque<2>, Show::kQuantity},
      {"separation_x", "", sep<0>, Show::kQuantity}, {"separation_y", "", sep<1>, Show::kQuantity}, {"separation_z", "", sep<2>, Show::kQuantity},
      {"separation_rank", "", [](const Telemetry& t) { return static_cast<double>(t.separation_rank); }, Show::kCount},
      {"thr0", "mN", thr<0>, Show::kQuantity}, {"thr1", "mN", thr<1>, Show::kQuantity}, {"thr2", "mN", thr<2>, Show::kQuantity},
      {"thr3", "mN", thr<3>, Show::kQuantity}, {"thr4", "mN", thr<4>, Show::kQuantity}, {"thr5", "mN", thr<5>, Show::kQuantity},
      {"thr6", "mN", thr<6>, Show::kQuantity}, {"thr7", "mN", thr<7>, Show::kQuantity}, {"thr8", "mN", thr<8>, Show::kQuantity},
      {"thr9", "mN", thr<9>, Show::kQuantity}, {"thr10", "mN", thr<10>, Show::kQuantity}, {"thr11", "mN", thr<11>, Show::kQuantity},
      {"rho0", "m", [](const Telemetry& t) { return t.rho0; }, Show::kQuantity},
      {"alpha", "", [](const Telemetry& t) { return t.alpha; }, Show::kQuantity},
      {"beta", "", [](const Telemetry& t) { return t.beta; }, Show::kQuantity},
      {"sensor_accepted", "", [](const Telemetry& t) { return static_cast<double>(t.sensor_accepted); }, Show::kCount},
      {"sensor_rejected", "", [](const Telemetry& t) { return static_cast<double>(t.sensor_rejected); }, Show::kCount},
      {"stale_ticks", "", [](const Telemetry& t) { return static_cast<double>(t.stale_ticks); }, Show::kCount},
      {"gnc_failures", "", [](const Telemetry& t) { return static_cast<double>(t.gnc_failures); }, Show::kCount},
      {"saturations", "", [](const Telemetry& t) { return static_cast<double>(t.saturations); }, Show::kCount},
      {"can_tx_errors", "", [](const Telemetry& t) { return static_cast<double>(t.can_tx_errors); }, Show::kCount},
      {"rx_errors", "", [](const Telemetry& t) { return static_cast<double>(t.rx_errors); }, Show::kCount},
      {"mode_changes", "", [](const Telemetry& t) { return static_cast<double>(t.mode_changes); }, Show::kCount},
      {"overruns", "", [](const Telemetry& t) { return static_cast<double>(t.overruns); }, Show::kCount},
      {"slips", "", [](const Telemetry& t) { return static_cast<double>(t.slips); }, Show::kCount},
      {"cycle_last_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_last_ns) / 1e3; }, Show::kQuantity},
      {"cycle_max_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_max_ns) / 1e3; }, Show::kQuantity},
      {"telemetry_dropped", "", [](const Telemetry& t) { return static_cast<double>(t.telemetry_dropped); }, Show::kCount},
      {"commands_accepted", "", [](const Telemetry& t) { return static_cast<double>(t.commands_accepted); }, Show::kCount},
      {"commands_rejected", "", [](const Telemetry& t) { return static_cast<double>(t.commands_rejected); }, Show::kCount},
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

namespace {
// Recorded unit -> displayed SI unit and the factor between them.
struct SiUnit {
  const char* recorded;
  const char* shown;
  double factor;
};
constexpr SiUnit kSiUnits[] = {{"mN", "N", 1e-3}, {"us", "s", 1e-6}};

const SiUnit* si_of(const Point& p) {
  for (const auto& u : kSiUnits) {
    if (p.unit == u.recorded) return &u;
  }
  return nullptr;
}
}  // namespace

const char* show_unit(const Point& p) {
  if (p.show != Show::kQuantity) return "";
  const SiUnit* u = si_of(p);
  return u != nullptr ? u->shown : p.unit.c_str();
}

const char* show_value(const Point& p, double v, char* buf, std::size_t n) {
  if (n == 0) return buf;
  switch (p.show) {
    case Show::kMode: {
      namespace fi = fsw::interfaces;
      if (v >= 0.0 && v < static_cast<double>(fi::kModeCount) && v == std::floor(v)) {
        std::snprintf(buf, n, "%s", fi::mode_name(static_cast<fi::Mode>(static_cast<int>(v))));
      } else {
        std::snprintf(buf, n, "?%g", v);  // not a mode code
      }
      return buf;
    }
    case Show::kCount:
      std::snprintf(buf, n, "%.0f", v);
      return buf;
    case Show::kQuantity:
      break;
  }
  const SiUnit* u = si_of(p);
  return engineering(u != nullptr ? v * u->factor : v, nullptr, buf, n, p.digits);
}

const char* show_with_unit(const Point& p, double v, char* buf, std::size_t n) {
  show_value(p, v, buf, n);
  const char* unit = show_unit(p);
  const std::size_t len = std::strlen(buf);
  if (unit[0] != '\0' && len + 1 < n) std::snprintf(buf + len, n - len, " %s", unit);
  return buf;
}

}  // namespace ground
