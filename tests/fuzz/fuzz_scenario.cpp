// libFuzzer target: the scenario files (fsw/config: toml++ parsing, TableReader's typed and
// range-checked reads, the cross-key checks of scenario.cpp). Every input is written to a file
// and loaded both as a SIL scenario and as the paper file; each load must end in a valid
// scenario or a ConfigError -- any other exception, a crash, an abort or undefined behaviour is
// a defect. Seeds: the real files, sim/scenarios/*.toml (named on the command line).
//
// The custom mutator works on lines: a `key = value` line gets a value on or across a range
// bound (0, -0, +-1, nan, inf, huge, tiny, 1000, integers past 64 bits, strings, booleans, arrays
// of every length), a line is dropped, duplicated or moved to another table, a table header is
// renamed (to another table, or a misspelt one, or an array of tables: [[faults]]), nested or
// repeated; otherwise libFuzzer's byte
// mutation (with the keys' dictionary) runs.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "config/scenario.hpp"
#include "mutate.hpp"

namespace {

std::string g_path;

void fail(const char* why, const char* what) {
  std::fprintf(stderr, "fuzz_scenario: %s: %s\n", why, what);
  std::abort();
}

std::vector<std::string> split_lines(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> lines;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      lines.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(static_cast<char>(data[i]));
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

std::string value(fuzz::Rng& r) {
  static const char* const kValues[] = {
      "0", "-0", "0.0", "-0.0", "1", "-1", "nan", "-nan", "inf", "-inf", "+inf", "1e308", "1e309",
      "-1e308", "1e-308", "4.9e-324", "1000", "1000.0", "1000.0000001", "999.999", "1001", "86400",
      "9223372036854775807", "-9223372036854775808", "9223372036854775808", "18446744073709551615",
      "4294967295", "4294967296", "2147483648", "0.01", "0.016777215", "0.016777216", "1e-9",
      "\"\"", "\"keep\"", "\"standby\"", "\"reconfig\"", "\"safe\"", "\"reconfiguration\"",
      "\"cho2013\"", "\"../../../etc/passwd\"", "true", "false", "[]", "[1]", "[1, 2]",
      "[1, 2, 3]", "[1, 2, 3, 4]", "[1, 2, 3, 4, 5]", "[nan, 1, 1]", "[\"a\", 1, 2]", "[[1], 2, 3]",
      "{}", "{ a = 1 }", "1979-05-27T07:32:00Z", "0x7FFFFFFFFFFFFFFF", "1_000", "6.5e0",
      "\"thruster_stuck_off\"", "\"thruster_stuck_on\"", "\"sensor_dropout\"", "\"sensor_bias\"", "11", "12", "33",
  };
  return kValues[r.below(sizeof kValues / sizeof kValues[0])];
}

bool is_table(const std::string& l) { return !l.empty() && l[0] == '['; }
std::size_t key_end(const std::string& l) {
  const std::size_t eq = l.find('=');
  return (eq == std::string::npos || is_table(l) || l[0] == '#') ? std::string::npos : eq;
}

std::size_t pick_line(fuzz::Rng& r, const std::vector<std::string>& lines, bool want_key) {
  for (int tries = 0; tries < 16; ++tries) {
    const std::size_t i = r.below(lines.size());
    if (!want_key || key_end(lines[i]) != std::string::npos) return i;
  }
  return r.below(lines.size());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("TMPDIR");
  g_path = std::string(dir != nullptr ? dir : "/tmp") + "/fuzz_scenario_" + std::to_string(getpid()) + ".toml";
  return 0;
}

extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size,
                                               unsigned int seed) {
  fuzz::Rng r(seed);
  std::vector<std::string> lines = split_lines(data, size);
  if (lines.empty() || r.chance(5)) return LLVMFuzzerMutate(data, size, max_size);
  const std::size_t i = pick_line(r, lines, true);
  switch (r.below(6)) {
    case 0:
    case 1:
    case 2: {  // a new value for a key
      const std::size_t eq = key_end(lines[i]);
      if (eq != std::string::npos) lines[i] = lines[i].substr(0, eq) + "= " + value(r);
      break;
    }
    case 3:  // drop a line (a required key or a table header goes missing)
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    case 4: {  // copy a line elsewhere (a duplicate key, a key in another table, a repeated table)
      const std::string l = lines[i];
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(r.below(lines.size() + 1)), l);
      break;
    }
    default: {  // rename or nest a table header
      const std::size_t j = pick_line(r, lines, false);
      if (is_table(lines[j])) {
        static const char* const kTables[] = {"[scenario]", "[sil]", "[sensors]", "[thrusters]", "[fsw]",
                                              "[fsw.pd]", "[reconfiguration]", "[vehicle]", "[earth]",
                                              "[leader]", "[follower]", "[formation]", "[attitude]",
                                              "[control]", "[pd]", "[run]", "[[sil]]", "[fsw.pd.x]",
                                              "[fleet]", "[recofiguration]", "[fsw.pdd]", "[[faults]]",
                                              "[faults]", "[[fleet]]"};
        lines[j] = kTables[r.below(sizeof kTables / sizeof kTables[0])];
      }
      break;
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  if (out.size() > max_size) return size;
  std::memcpy(data, out.data(), out.size());
  return out.size();
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (g_path.empty()) (void)LLVMFuzzerInitialize(nullptr, nullptr);
  std::FILE* f = std::fopen(g_path.c_str(), "wb");
  if (f == nullptr) fail("cannot write", g_path.c_str());
  if (size > 0 && std::fwrite(data, 1, size, f) != size) fail("cannot write", g_path.c_str());
  std::fclose(f);
  for (int kind = 0; kind < 2; ++kind) {
    try {
      if (kind == 0) {
        const fsw::config::SilScenario s = fsw::config::load_sil_scenario(g_path);
        if (!(s.sil.rate_hz > 0.0 && s.sil.rate_hz <= fsw::config::kMaxRateHz)) fail("accepted rate_hz", "");
        if (!(s.sil.duration_periods > 0.0 && s.sil.duration_periods <= fsw::config::kMaxDurationPeriods)) {
          fail("accepted duration_periods", "");
        }
        if (s.fsw.rate_hz && !(*s.fsw.rate_hz > 0.0 && *s.fsw.rate_hz <= fsw::config::kMaxRateHz)) {
          fail("accepted [fsw].rate_hz", "");
        }
        if (s.fsw.mass && !(*s.fsw.mass > 0.0)) fail("accepted [fsw].mass", "");
        if (s.faults.size() > static_cast<std::size_t>(fsw::config::kMaxFaults)) fail("accepted > 32 faults", "");
        for (const fsw::config::FaultEntry& e : s.faults) {
          const int slots = static_cast<int>(fsw::interfaces::kNumThrusters);
          const bool slot_ok = e.is_thruster() ? e.slot >= 0 && e.slot < slots : e.slot == -1;
          if (!slot_ok || e.follower < 1 || e.follower > s.fleet.followers || !(e.start >= 0.0) ||
              (e.end && !(*e.end > e.start))) {
            fail("accepted a bad [[faults]] entry", "");
          }
          if (e.kind == fsw::config::FaultKind::kThrusterStuckOn && !(e.level > 0.0 && e.level <= 1.0)) {
            fail("accepted a stuck-on level outside (0, 1]", "");
          }
        }
      } else {
        const fsw::config::PaperScenario p = fsw::config::load_paper_scenario(g_path);
        if (!(p.follower.mass > 0.0) || !(p.run.duration_periods > 0.0)) fail("accepted a paper file", "");
      }
    } catch (const fsw::config::ConfigError& e) {
      if (std::strstr(e.what(), g_path.c_str()) == nullptr) fail("ConfigError does not name the file", e.what());
    } catch (const std::exception& e) {
      fail("exception other than ConfigError", e.what());
    } catch (...) {
      fail("unknown exception", "");
    }
  }
  return 0;
}
