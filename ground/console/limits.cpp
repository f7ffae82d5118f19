#include "console/limits.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <sstream>
#include <span>
#include <string_view>
#include <vector>

#include "config/known_keys.hpp"
#include "console/points.hpp"

namespace ground {

const char* to_string(LimitState s) {
  switch (s) {
    case LimitState::kGreen: return "GREEN";
    case LimitState::kYellowLow: return "YELLOW_LOW";
    case LimitState::kYellowHigh: return "YELLOW_HIGH";
    case LimitState::kRedLow: return "RED_LOW";
    case LimitState::kRedHigh: return "RED_HIGH";
  }
  return "?";
}

int severity(LimitState s) {
  switch (s) {
    case LimitState::kGreen: return 0;
    case LimitState::kYellowLow:
    case LimitState::kYellowHigh: return 1;
    case LimitState::kRedLow:
    case LimitState::kRedHigh: return 2;
  }
  return 0;
}

LimitState LimitDef::classify(double v) const {
  if (red_low && v < *red_low) return LimitState::kRedLow;
  if (red_high && v > *red_high) return LimitState::kRedHigh;
  if (yellow_low && v < *yellow_low) return LimitState::kYellowLow;
  if (yellow_high && v > *yellow_high) return LimitState::kYellowHigh;
  if (v != v) return LimitState::kRedHigh;  // NaN is never nominal
  return LimitState::kGreen;
}

void LimitsMonitor::add(const LimitDef& def) {
  defs_.push_back(def);
  status_.push_back(LimitStatus{});
}

namespace {

constexpr std::string_view kTables[] = {"limits"};  // the file's tables
constexpr std::string_view kThresholds[] = {"red_low", "yellow_low", "yellow_high", "red_high"};

std::string nearest(std::string_view name, std::span<const std::string_view> accepted) {
  return std::string(fsw::config::nearest_name(name, accepted));  // by edit distance
}

// An unknown table, point or key: the file, the name and the nearest accepted one.
bool unknown_names(const toml::table& t, const std::string& origin, std::string* error) {
  for (const auto& [key, node] : t) {
    const std::string_view k = key.str();
    if (std::find(std::begin(kTables), std::end(kTables), k) != std::end(kTables)) continue;
    *error = origin + ": [" + std::string(k) + "]: unknown table (did you mean [" +
             nearest(k, kTables) + "]?)";
    return false;
  }
  const toml::table* lim = t["limits"].as_table();
  if (lim == nullptr) return true;
  std::vector<std::string_view> points;
  for (const Point& p : telemetry_points()) points.emplace_back(p.name);
  for (const auto& [key, node] : *lim) {
    const std::string name(key.str());
    if (point_index(name) < 0) {
      *error = origin + ": [limits." + name + "]: unknown telemetry point (did you mean [limits." +
               nearest(name, points) + "]?)";
      return false;
    }
    const toml::table* p = node.as_table();
    if (p == nullptr) continue;  // load_table reports it
    for (const auto& [k, v] : *p) {
      const std::string_view kn = k.str();
      if (std::find(std::begin(kThresholds), std::end(kThresholds), kn) != std::end(kThresholds)) continue;
      *error = origin + ": [limits." + name + "]." + std::string(kn) + ": unknown key (did you mean [limits." + name +
               "]." + nearest(kn, kThresholds) + "?)";
      return false;
    }
  }
  return true;
}

bool load_table(const toml::table& t, const std::string& origin, std::vector<LimitDef>* defs,
                std::string* error) {
  if (!unknown_names(t, origin, error)) return false;
  const toml::table* lim = t["limits"].as_table();
  if (lim == nullptr) {
    *error = origin + ": no [limits] table";
    return false;
  }
  for (const auto& [key, node] : *lim) {
    const std::string name(key.str());
    const toml::table* p = node.as_table();
    if (p == nullptr) {
      *error = origin + ": limits." + name + " is not a table";
      return false;
    }
    LimitDef d;
    d.point = name;
    d.index = point_index(name);
    if (d.index < 0) {
      *error = origin + ": unknown telemetry point '" + name + "'";
      return false;
    }
    for (const auto& [k, v] : *p) {
      const std::string kn(k.str());
      const auto x = v.value<double>();
      if (!x) {
        *error = origin + ": limits." + name + "." + kn + " is not a number";
        return false;
      }
      if (kn == "red_low") d.red_low = *x;
      else if (kn == "yellow_low") d.yellow_low = *x;
      else if (kn == "yellow_high") d.yellow_high = *x;
      else if (kn == "red_high") d.red_high = *x;
      else {
        *error = origin + ": limits." + name + ": unknown key '" + kn + "'";
        return false;
      }
    }
    if ((d.red_low && d.yellow_low && *d.red_low > *d.yellow_low) ||
        (d.red_high && d.yellow_high && *d.red_high < *d.yellow_high) ||
        (d.yellow_low && d.yellow_high && *d.yellow_low > *d.yellow_high) ||
        (d.red_low && d.red_high && *d.red_low > *d.red_high)) {
      *error = origin + ": limits." + name + ": thresholds out of order";
      return false;
    }
    defs->push_back(d);
  }
  return true;
}

}  // namespace

bool LimitsMonitor::load_file(const std::string& path, std::string* error) {
  try {
    const toml::table t = toml::parse_file(path);
    std::vector<LimitDef> defs;
    if (!load_table(t, path, &defs, error)) return false;
    defs_.clear();
    status_.clear();
    for (const auto& d : defs) add(d);
    return true;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ": " << e.description() << " (line " << e.source().begin.line << ")";
    *error = os.str();
    return false;
  }
}

bool LimitsMonitor::load_string(const std::string& toml_text, std::string* error) {
  try {
    const toml::table t = toml::parse(toml_text);
    std::vector<LimitDef> defs;
    if (!load_table(t, "limits", &defs, error)) return false;
    defs_.clear();
    status_.clear();
    for (const auto& d : defs) add(d);
    return true;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << "limits: " << e.description() << " (line " << e.source().begin.line << ")";
    *error = os.str();
    return false;
  }
}

std::vector<LimitTransition> LimitsMonitor::update(const Telemetry& t) {
  std::vector<LimitTransition> out;
  const auto& pts = telemetry_points();
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    const double v = pts[static_cast<std::size_t>(defs_[i].index)].get(t);
    LimitStatus& s = status_[i];
    s.value = v;
    s.current = defs_[i].classify(v);
    if (severity(s.current) > severity(s.latched)) {
      out.push_back({defs_[i].point, s.latched, s.current, v});
      s.latched = s.current;
      s.worst_value = v;
    }
  }
  return out;
}

bool LimitsMonitor::acknowledge(const std::string& point) {
  bool found = false;
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    if (point == "all" || defs_[i].point == point) {
      status_[i].latched = status_[i].current;
      status_[i].worst_value = status_[i].value;
      found = true;
    }
  }
  return found;
}

const LimitStatus* LimitsMonitor::status_of(const std::string& point) const {
  for (std::size_t i = 0; i < defs_.size(); ++i) {
    if (defs_[i].point == point) return &status_[i];
  }
  return nullptr;
}

int LimitsMonitor::latched_count() const {
  int n = 0;
  for (const auto& s : status_) n += severity(s.latched) > 0 ? 1 : 0;
  return n;
}

}  // namespace ground
