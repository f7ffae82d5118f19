#include "console/limits.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <array>
#include <iterator>
#include <sstream>
#include <span>
#include <string_view>
#include <vector>

#include "config/known_keys.hpp"
#include "console/fleet_ids.hpp"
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

constexpr std::string_view kTables[] = {"limits", "follower"};  // the file's top-level tables

// The thresholds of a point, in ascending order (a point's thresholds must be in this order, any
// may be absent): the file's key and the LimitDef member it sets. The one list of their names.
struct Threshold {
  std::string_view key;
  std::optional<double> LimitDef::*member;
};
constexpr Threshold kThresholds[] = {{"red_low", &LimitDef::red_low},
                                     {"yellow_low", &LimitDef::yellow_low},
                                     {"yellow_high", &LimitDef::yellow_high},
                                     {"red_high", &LimitDef::red_high}};
constexpr auto kThresholdKeys = [] {
  std::array<std::string_view, std::size(kThresholds)> keys{};
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = kThresholds[i].key;
  return keys;
}();

const Threshold* find_threshold(std::string_view key) {
  for (const Threshold& th : kThresholds) {
    if (th.key == key) return &th;
  }
  return nullptr;
}

// Every threshold present is at most every later one present (kThresholds order).
bool thresholds_in_order(const LimitDef& d) {
  for (std::size_t i = 0; i < std::size(kThresholds); ++i) {
    const auto& lo = d.*kThresholds[i].member;
    for (std::size_t j = i + 1; j < std::size(kThresholds) && lo; ++j) {
      const auto& hi = d.*kThresholds[j].member;
      if (hi && *lo > *hi) return false;
    }
  }
  return true;
}

std::string nearest(std::string_view name, std::span<const std::string_view> accepted) {
  return std::string(fsw::config::nearest_name(name, accepted));  // by edit distance
}

std::string nearest_point(std::string_view name) {
  std::vector<std::string_view> points;
  for (const Point& p : telemetry_points()) points.emplace_back(p.name);
  return nearest(name, points);
}

// An unknown top-level table: the file, the name and the nearest accepted one.
bool unknown_tables(const toml::table& t, const std::string& origin, std::string* error) {
  for (const auto& [key, node] : t) {
    const std::string_view k = key.str();
    if (std::find(std::begin(kTables), std::end(kTables), k) != std::end(kTables)) continue;
    *error = origin + ": [" + std::string(k) + "]: unknown table (did you mean [" + nearest(k, kTables) + "]?)";
    return false;
  }
  return true;
}

// The [limits] table of `t` (the file itself, or one follower's section): one table per point.
bool load_table(const toml::table& t, const std::string& origin, const std::string& where,
                std::vector<LimitDef>* defs, std::string* error) {
  const toml::table* lim = t["limits"].as_table();
  if (lim == nullptr) {
    *error = origin + ": no [" + where + "limits] table";
    return false;
  }
  for (const auto& [key, node] : *lim) {
    const std::string name(key.str());
    const toml::table* p = node.as_table();
    if (p == nullptr) {
      *error = origin + ": " + where + "limits." + name + " is not a table";
      return false;
    }
    LimitDef d;
    d.point = name;
    d.index = point_index(name);
    if (d.index < 0) {
      *error = origin + ": [" + where + "limits." + name + "]: unknown telemetry point (did you mean [" + where +
               "limits." + nearest_point(name) + "]?)";
      return false;
    }
    for (const auto& [k, v] : *p) {
      const std::string kn(k.str());
      const auto x = v.value<double>();
      if (!x) {
        *error = origin + ": " + where + "limits." + name + "." + kn + " is not a number";
        return false;
      }
      const Threshold* th = find_threshold(kn);
      if (th == nullptr) {
        const std::string table = "[" + where + "limits." + name + "]";
        *error = origin + ": " + table + "." + kn + ": unknown key (did you mean " + table + "." +
                 nearest(kn, kThresholdKeys) + "?)";
        return false;
      }
      if (!std::isfinite(*x)) {  // NaN never compares true: the limit would look armed and watch nothing
        *error = origin + ": " + where + "limits." + name + "." + kn + " is not a finite number";
        return false;
      }
      d.*th->member = *x;
    }
    if (!thresholds_in_order(d)) {
      *error = origin + ": " + where + "limits." + name + ": thresholds out of order";
      return false;
    }
    defs->push_back(d);
  }
  return true;
}

// [follower.<K>] sections: each holds only a limits table of the same form as the file's.
bool load_followers(const toml::table& t, const std::string& origin,
                    std::vector<std::pair<std::uint32_t, std::vector<LimitDef>>>* out, std::string* error) {
  const toml::node* node = t.get("follower");
  if (node == nullptr) return true;
  const toml::table* f = node->as_table();
  if (f == nullptr) {
    *error = origin + ": follower is not a table (want [follower.<K>.limits.<point>])";
    return false;
  }
  if (f->size() > kMaxFollowers) {
    *error = origin + ": " + std::to_string(f->size()) + " follower sections, at most " + std::to_string(kMaxFollowers);
    return false;
  }
  for (const auto& [key, sec] : *f) {
    const std::string name(key.str());
    std::uint32_t id = 0;
    if (!parse_spacecraft_id(name, &id)) {  // a follower id as a section name: "2", not "02"
      *error = origin + ": follower." + name + ": not a spacecraft id (" + spacecraft_id_range() + ")";
      return false;
    }
    const toml::table* st = sec.as_table();
    if (st == nullptr) {
      *error = origin + ": follower." + name + " is not a table";
      return false;
    }
    for (const auto& [k, v] : *st) {
      if (k.str() != "limits") {
        *error = origin + ": follower." + name + ": unknown key '" + std::string(k.str()) + "' (only limits)";
        return false;
      }
    }
    std::vector<LimitDef> defs;
    if (!load_table(*st, origin, "follower." + name + ".", &defs, error)) return false;
    out->emplace_back(id, std::move(defs));
  }
  std::sort(out->begin(), out->end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return true;
}

// The whole file: the default set ([limits], required unless follower sections are given) and
// the follower sections. The file's top-level tables are these two.
bool load_document(const toml::table& t, const std::string& origin, std::vector<LimitDef>* defaults,
                   std::vector<std::pair<std::uint32_t, std::vector<LimitDef>>>* followers, std::string* error) {
  if (!unknown_tables(t, origin, error) || !load_followers(t, origin, followers, error)) return false;
  if (t.get("limits") == nullptr && !followers->empty()) return true;
  return load_table(t, origin, "", defaults, error);
}

}  // namespace

std::vector<LimitDef> LimitsConfig::defs_for(std::uint32_t id) const {
  std::vector<LimitDef> out = defaults_;
  for (const auto& [fid, defs] : overrides_) {
    if (fid != id) continue;
    for (const auto& d : defs) {
      auto it = std::find_if(out.begin(), out.end(), [&](const LimitDef& x) { return x.point == d.point; });
      if (it != out.end()) *it = d;
      else out.push_back(d);
    }
  }
  return out;
}

template <class Parse>
bool LimitsConfig::load(const Parse& parse, const std::string& origin, std::string* error) {
  try {
    const toml::table t = parse();
    std::vector<LimitDef> defaults;
    std::vector<std::pair<std::uint32_t, std::vector<LimitDef>>> followers;
    if (!load_document(t, origin, &defaults, &followers, error)) return false;
    defaults_ = std::move(defaults);
    overrides_ = std::move(followers);
    return true;
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << origin << ": " << e.description() << " (line " << e.source().begin.line << ")";
    *error = os.str();
    return false;
  }
}

// Opened without blocking (a FIFO would hold the console at start-up until a writer came) and
// read only if it is a regular file of at most kMaxLimitsFileBytes (a device such as /dev/zero
// never ends).
bool LimitsConfig::load_file(const std::string& path, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    *error = path + ": " + std::strerror(errno);
    return false;
  }
  std::string text, why;
  const std::string too_big = path + ": larger than " + std::to_string(kMaxLimitsFileBytes) + " bytes";
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    why = path + ": not a regular file";
  } else if (static_cast<std::uint64_t>(st.st_size) > kMaxLimitsFileBytes) {
    why = too_big;
  } else {
    char buf[4096];
    ssize_t n = 0;
    while (text.size() <= kMaxLimitsFileBytes && (n = ::read(fd, buf, sizeof buf)) > 0) text.append(buf, static_cast<std::size_t>(n));
    if (n < 0) why = path + ": " + std::strerror(errno);
    else if (text.size() > kMaxLimitsFileBytes) why = too_big;  // it grew while read
  }
  ::close(fd);
  if (!why.empty()) {
    *error = why;
    return false;
  }
  return load([&] { return toml::parse(text, path); }, path, error);
}

bool LimitsConfig::load_string(const std::string& toml_text, std::string* error) {
  return load([&] { return toml::parse(toml_text); }, "limits", error);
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
