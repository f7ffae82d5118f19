#include "config/fault_parse.hpp"

#include <string>

#include "config/scenario.hpp"
#include "config/table_reader.hpp"
#include "interfaces/thruster_layout.hpp"

namespace fsw::config {
namespace {

struct KindName {
  FaultKind kind;
  std::string_view name;
};
constexpr KindName kKinds[] = {{FaultKind::kThrusterStuckOff, "thruster_stuck_off"},
                               {FaultKind::kThrusterStuckOn, "thruster_stuck_on"},
                               {FaultKind::kSensorDropout, "sensor_dropout"},
                               {FaultKind::kSensorBias, "sensor_bias"}};

std::string entry_name(std::size_t i) { return "faults[" + std::to_string(i) + "]"; }

FaultKind kind_of(const TableReader& r) {
  const std::optional<std::string> name = r.optional_string("kind");
  if (!name) {
    throw ConfigError(r.file() + ": [" + r.table_name() + "].kind: missing (required: \"thruster_stuck_off\", "
                      "\"thruster_stuck_on\", \"sensor_dropout\" or \"sensor_bias\")");
  }
  for (const KindName& k : kKinds) {
    if (k.name == *name) return k.kind;
  }
  r.fail("kind", "unknown fault kind (accepted: \"thruster_stuck_off\", \"thruster_stuck_on\", "
                 "\"sensor_dropout\", \"sensor_bias\")");
}

// A kind-specific key given to another kind is refused, not ignored.
void refuse_key(const TableReader& r, const char* key, std::string_view kind, const char* owners) {
  if (r.has(key)) r.fail(key, "not a key of kind \"" + std::string(kind) + "\" (a key of " + owners + ")");
}

FaultEntry parse_entry(const TableReader& r, int followers) {
  FaultEntry f;
  f.kind = kind_of(r);
  const std::string_view kind = fault_kind_name(f.kind);
  f.follower = static_cast<int>(r.integer("follower", closed(1, followers)));
  f.start = r.number("start", non_negative());
  f.end = r.optional_number("end", above(f.start));
  if (f.is_thruster()) {
    f.slot = static_cast<int>(r.integer("slot", closed(0, static_cast<double>(interfaces::kNumThrusters - 1))));
  } else {
    refuse_key(r, "slot", kind, "thruster_stuck_off and thruster_stuck_on");
  }
  if (f.kind == FaultKind::kThrusterStuckOn) {
    f.level = r.number("level", open_closed(0.0, 1.0));
  } else {
    refuse_key(r, "level", kind, "thruster_stuck_on");
  }
  if (f.kind == FaultKind::kSensorBias) {
    f.position_m = r.numbers<3>("position_m", closed(-kMaxSensorBiasM, kMaxSensorBiasM));
  } else {
    refuse_key(r, "position_m", kind, "sensor_bias");
  }
  return f;
}

bool overlap(const FaultEntry& a, const FaultEntry& b) {
  const bool a_before_b = a.end && *a.end <= b.start;
  const bool b_before_a = b.end && *b.end <= a.start;
  return !a_before_b && !b_before_a;
}

// Same follower, and the same thruster slot or the same sensor kind.
bool conflict(const FaultEntry& a, const FaultEntry& b) {
  if (a.follower != b.follower || a.is_thruster() != b.is_thruster()) return false;
  if (a.is_thruster() ? a.slot != b.slot : a.kind != b.kind) return false;
  return overlap(a, b);
}

}  // namespace

std::string_view fault_kind_name(FaultKind k) {
  for (const KindName& n : kKinds) {
    if (n.kind == k) return n.name;
  }
  return "unknown";
}

std::vector<FaultEntry> parse_faults(const std::string& file, const toml::table& root, int followers,
                                     const TableSchema* schema) {
  std::vector<FaultEntry> out;
  const toml::node* n = root.get("faults");
  if (n == nullptr) return out;
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    throw ConfigError(file + ": faults: must be an array of tables ([[faults]] entries)");
  }
  if (a->size() > static_cast<std::size_t>(kMaxFaults)) {
    throw ConfigError(file + ": [[faults]]: " + std::to_string(a->size()) + " entries (accepted: at most " +
                      std::to_string(kMaxFaults) + ")");
  }
  for (std::size_t i = 0; i < a->size(); ++i) {
    out.push_back(parse_entry(TableReader(file, entry_name(i), a->get(i)->as_table(), schema), followers));
    for (std::size_t j = 0; j < i; ++j) {
      if (!conflict(out[j], out[i])) continue;
      const std::string what = out[i].is_thruster() ? "thruster slot " + std::to_string(out[i].slot)
                                                    : "kind \"" + std::string(fault_kind_name(out[i].kind)) + "\"";
      throw ConfigError(file + ": [" + entry_name(i) + "]: its window overlaps [" + entry_name(j) +
                        "] (same follower " + std::to_string(out[i].follower) + ", " + what +
                        "; accepted: disjoint windows [start, end))");
    }
  }
  return out;
}

void check_fault_followers(const std::string& file, const std::vector<FaultEntry>& faults, int followers) {
  for (std::size_t i = 0; i < faults.size(); ++i) {
    if (faults[i].follower > followers) {
      throw ConfigError(file + ": [" + entry_name(i) + "].follower = " + std::to_string(faults[i].follower) +
                        ": out of range (accepted: [1, " + std::to_string(followers) + "], the run's followers)");
    }
  }
}

}  // namespace fsw::config
