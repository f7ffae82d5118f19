#include "config/fleet_table.hpp"

#include <cmath>
#include <numbers>

#include "config/ranges.hpp"
#include "config/scenario.hpp"
#include "config/table_reader.hpp"

namespace fsw::config {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& reason) {
  throw ConfigError(path + ": [fleet]." + key + ": " + reason);
}

double checked(const std::string& path, const std::string& key, const toml::node& n, const Range& r) {
  std::optional<double> v;
  if (const auto* f = n.as_floating_point()) v = f->get();
  if (const auto* i = n.as_integer()) v = static_cast<double>(i->get());
  if (!v || !r.contains(*v)) fail(path, key, "each entry must be a number, " + r.describe());
  return *v;
}

// An array of exactly `count` numbers in r.
std::vector<double> number_list(const TableReader& t, const char* key, int count, const Range& r) {
  const std::string& path = t.file();
  const toml::node* n = t.get(key);
  const toml::array* a = n == nullptr ? nullptr : n->as_array();
  if (a == nullptr) fail(path, key, "wrong type, expected an array of numbers");
  if (static_cast<int>(a->size()) != count) {
    fail(path, key, "has " + std::to_string(a->size()) + " entries, followers = " + std::to_string(count));
  }
  std::vector<double> out;
  out.reserve(a->size());
  for (const toml::node& e : *a) out.push_back(checked(path, key, e, r));
  return out;
}

std::vector<std::array<double, 6>> state_list(const TableReader& t, int count) {
  const std::string& path = t.file();
  const toml::node* n = t.get("hill_states");
  const toml::array* a = n == nullptr ? nullptr : n->as_array();
  if (a == nullptr) fail(path, "hill_states", "missing (required with placement = \"explicit\": one [x, y, z, x', y', z'] per follower)");
  if (static_cast<int>(a->size()) != count) {
    fail(path, "hill_states", "has " + std::to_string(a->size()) + " entries, followers = " + std::to_string(count));
  }
  std::vector<std::array<double, 6>> out;
  for (const toml::node& row : *a) {
    const toml::array* r = row.as_array();
    if (r == nullptr || r->size() != 6) fail(path, "hill_states", "each entry must be [x, y, z, x', y', z']");
    std::array<double, 6> s{};
    for (std::size_t i = 0; i < 6; ++i) s[i] = checked(path, "hill_states", *r->get(i), closed(-1e6, 1e6));
    out.push_back(s);
  }
  return out;
}

Placement placement_of(const std::string& path, const std::string& name) {
  if (name == "pco") return Placement::kPco;
  if (name == "nested") return Placement::kNested;
  if (name == "explicit") return Placement::kExplicit;
  fail(path, "placement", "\"" + name + "\" (accepted: \"pco\", \"nested\", \"explicit\")");
}

}  // namespace

double FleetTable::rho0_of(int k, double common) const {
  return radii_m.empty() ? common : radii_m[static_cast<std::size_t>(k - 1)];
}

double FleetTable::phase_of(int k) const {
  if (!phases_deg.empty()) return phases_deg[static_cast<std::size_t>(k - 1)] * std::numbers::pi / 180.0;
  return 2.0 * std::numbers::pi * static_cast<double>(k - 1) / static_cast<double>(followers);
}

FleetTable parse_fleet(const TableReader& r) {
  const std::string& path = r.file();
  FleetTable f;
  f.in_file = r.present();
  f.followers = static_cast<int>(r.optional_integer("followers", closed(1, kMaxFollowers)).value_or(1));
  f.placement = placement_of(path, r.optional_string("placement").value_or("pco"));
  f.keep_out_m = r.optional_number("keep_out_m", non_negative()).value_or(0.0);
  if (f.placement == Placement::kNested || r.has("radii_m")) {
    if (!r.has("radii_m")) fail(path, "radii_m", "missing (required with placement = \"nested\")");
    f.radii_m = number_list(r, "radii_m", f.followers, pco_radius_range());
  }
  if (r.has("phases_deg")) f.phases_deg = number_list(r, "phases_deg", f.followers, closed(-360.0, 360.0));
  if (f.placement == Placement::kExplicit) f.hill_states = state_list(r, f.followers);
  return f;
}

}  // namespace fsw::config
