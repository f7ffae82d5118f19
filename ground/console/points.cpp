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
template <auto M> double count(const Telemetry& t) { return static_cast<double>(t.*M); }

std::vector<Point> make_points() {
  // Quantities unless said otherwise (Point::show); the unit is the recorded value's.
  std::vector<Point> p = {
      {"seq", "", count<&Telemetry::seq>, Show::kCount},
      {"step", "", count<&Telemetry::step>, Show::kCount},
      {"t", "s", [](const Telemetry& t) { return t.t; }, Show::kQuantity, 6},
      {"mode", "", count<&Telemetry::mode>, Show::kMode},
      {"gnc_status", "", count<&Telemetry::gnc_status>, Show::kCount},
      {"e1", "m", [](const Telemetry& t) { return t.e1; }},
      {"e2", "m", [](const Telemetry& t) { return t.e2; }},
      {"e3_deg", "deg", [](const Telemetry& t) { return t.e3_deg; }},
      {"e4", "", [](const Telemetry& t) { return t.e4; }},
      {"force_x", "N", force<0>}, {"force_y", "N", force<1>}, {"force_z", "N", force<2>},
      {"torque_x", "N m", torque<0>}, {"torque_y", "N m", torque<1>}, {"torque_z", "N m", torque<2>},
      {"separation_x", "", sep<0>}, {"separation_y", "", sep<1>}, {"separation_z", "", sep<2>},
      {"separation_rank", "", count<&Telemetry::separation_rank>, Show::kCount},
      {"thr0", "mN", thr<0>}, {"thr1", "mN", thr<1>}, {"thr2", "mN", thr<2>},
      {"thr3", "mN", thr<3>}, {"thr4", "mN", thr<4>}, {"thr5", "mN", thr<5>},
      {"thr6", "mN", thr<6>}, {"thr7", "mN", thr<7>}, {"thr8", "mN", thr<8>},
      {"thr9", "mN", thr<9>}, {"thr10", "mN", thr<10>}, {"thr11", "mN", thr<11>},
      {"rho0", "m", [](const Telemetry& t) { return t.rho0; }},
      {"alpha", "", [](const Telemetry& t) { return t.alpha; }},
      {"beta", "", [](const Telemetry& t) { return t.beta; }},
      {"sensor_accepted", "", count<&Telemetry::sensor_accepted>, Show::kCount},
      {"sensor_rejected", "", count<&Telemetry::sensor_rejected>, Show::kCount},
      {"stale_ticks", "", count<&Telemetry::stale_ticks>, Show::kCount},
      {"gnc_failures", "", count<&Telemetry::gnc_failures>, Show::kCount},
      {"saturations", "", count<&Telemetry::saturations>, Show::kCount},
      {"can_tx_errors", "", count<&Telemetry::can_tx_errors>, Show::kCount},
      {"rx_errors", "", count<&Telemetry::rx_errors>, Show::kCount},
      {"mode_changes", "", count<&Telemetry::mode_changes>, Show::kCount},
      {"overruns", "", count<&Telemetry::overruns>, Show::kCount},
      {"slips", "", count<&Telemetry::slips>, Show::kCount},
      {"cycle_last_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_last_ns) / 1e3; }},
      {"cycle_max_us", "us", [](const Telemetry& t) { return static_cast<double>(t.cycle_max_ns) / 1e3; }},
      {"telemetry_dropped", "", count<&Telemetry::telemetry_dropped>, Show::kCount},
      {"commands_accepted", "", count<&Telemetry::commands_accepted>, Show::kCount},
      {"commands_rejected", "", count<&Telemetry::commands_rejected>, Show::kCount},
      // Last, so that the columns before it keep their places: which follower a row is from.
      {"spacecraft_id", "", count<&Telemetry::spacecraft_id>, Show::kCount},
      // The ground link's flood and revocation counters (docs/ground.md "Security").
      {"commands_reader_full", "", count<&Telemetry::commands_reader_full>, Show::kCount},
      {"crl_reloads", "", count<&Telemetry::crl_reloads>, Show::kCount},
      {"telemetry_readers", "", count<&Telemetry::telemetry_readers>, Show::kCount},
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
