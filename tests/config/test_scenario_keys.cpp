// fsw/config: a table or key a scenario file does not have is refused before any value is read,
// with the file, the table, the key, the nearest accepted name and the line; every shipped
// scenario file has only accepted names.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "config/known_keys.hpp"
#include "config/scenario.hpp"
#include "config/table_reader.hpp"

namespace {

namespace cfg = fsw::config;
namespace fs = std::filesystem;
const std::string kDir = FSW_SCENARIO_DIR;

std::string write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "fsw_scenario_keys_test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The shipped file with the first occurrence of `from` replaced by `to`, as `name`.
std::string shipped_with(const std::string& file, const std::string& from, const std::string& to,
                         const std::string& name) {
  std::string text = read_text(kDir + "/" + file);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  return write_file(name, text);
}

// The ConfigError text of loading `path` as a SIL scenario (or as the paper file); "" if none.
std::string sil_error(const std::string& path) {
  try {
    (void)cfg::load_sil_scenario(path);
  } catch (const cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string paper_error(const std::string& path) {
  try {
    (void)cfg::load_paper_scenario(path);
  } catch (const cfg::ConfigError& e) {
    return e.what();
  }
  return "";
}

// Wagner-Fischer examples with the optimal-string-alignment transposition: kitten -> sitting 3
// (k->s, e->i, +g), "CA" -> "ABC" 3 in OSA (unrestricted Damerau-Levenshtein gives 2: OSA never
// edits a transposed pair again).
TEST(ScenarioKeys, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(cfg::edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(cfg::edit_distance("", "abc"), 3u);
  EXPECT_EQ(cfg::edit_distance("abc", ""), 3u);
  EXPECT_EQ(cfg::edit_distance("stale_limt", "stale_limit"), 1u);
  EXPECT_EQ(cfg::edit_distance("stale_limit", "stale_limit"), 0u);
  EXPECT_EQ(cfg::edit_distance("ab", "ba"), 1u);
  EXPECT_EQ(cfg::edit_distance("CA", "ABC"), 3u);
  EXPECT_EQ(cfg::edit_distance("flaw", "lawn"), 2u);
}

TEST(ScenarioKeys, MisspelledKeyNamesFileTableKeyNearestAndLine) {
  const std::string path = write_file("misspelled_key.toml", "[sil]\nrate_hz = 10.0\n\n[fsw]\nrho0 = 2000.0\nstale_limt = 5\n");
  EXPECT_EQ(sil_error(path), path + ": [fsw].stale_limt: unknown key (did you mean [fsw].stale_limit?) (line 6)");
  // The same misspelling in the shipped scenario: no default stale limit is flown.
  const std::string shipped = shipped_with("cho2013_sil.toml", "\nstale_limit = 100", "\nstale_limt = 100",
                                           "cho2013_stale_limt.toml");
  const std::string e = sil_error(shipped);
  EXPECT_EQ(e.find(shipped + ": [fsw].stale_limt: unknown key (did you mean [fsw].stale_limit?) (line "), 0u) << e;
  const std::string fleet = write_file("fleet_key.toml", "[fleet]\nfolowers = 3\n");
  EXPECT_EQ(sil_error(fleet), fleet + ": [fleet].folowers: unknown key (did you mean [fleet].followers?) (line 2)");
  const std::string pd = write_file("pd_key.toml", "[fsw.pd]\nenabled = true\nkdd = 0.02\n");
  EXPECT_EQ(sil_error(pd), pd + ": [fsw.pd].kdd: unknown key (did you mean [fsw.pd].kd?) (line 3)");
  const std::string paper = shipped_with("cho2013.toml", "\nj2 =", "\nj_2 =", "cho2013_j_2.toml");
  EXPECT_EQ(paper_error(paper).find(paper + ": [earth].j_2: unknown key (did you mean [earth].j2?) (line "), 0u)
      << paper_error(paper);
}

TEST(ScenarioKeys, MisspelledTableNamesTheNearestTable) {
  const std::string path = write_file("misspelled_table.toml", "[scenario]\nkind = \"cho2013\"\n[recofiguration]\nomega = 1.0\n");
  EXPECT_EQ(sil_error(path), path + ": [recofiguration]: unknown table (did you mean [reconfiguration]?) (line 3)");
  // In the shipped case 1 the unknown table is reported before the missing [reconfiguration]
  // that its kind requires.
  const std::string shipped = shipped_with("yoshimura2018_case1_sil.toml", "\n[reconfiguration]\n", "\n[recofiguration]\n",
                                           "case1_recofiguration.toml");
  const std::string e = sil_error(shipped);
  EXPECT_EQ(e.find(shipped + ": [recofiguration]: unknown table (did you mean [reconfiguration]?) (line "), 0u) << e;
  const std::string sub = write_file("misspelled_sub_table.toml", "[fsw]\nrho0 = 2000.0\n[fsw.pdd]\nkd = 0.02\n");
  EXPECT_EQ(sil_error(sub), sub + ": [fsw.pdd]: unknown table (did you mean [fsw.pd]?) (line 3)");
  const std::string paper = shipped_with("cho2013.toml", "\n[formation]", "\n[formaton]", "cho2013_formaton.toml");
  EXPECT_EQ(paper_error(paper).find(paper + ": [formaton]: unknown table (did you mean [formation]?) (line "), 0u)
      << paper_error(paper);
}

TEST(ScenarioKeys, KeyInTheWrongTablePointsToItsTable) {
  const std::string mass = write_file("wrong_table_mass.toml", "[sil]\nrate_hz = 10.0\nmass = 6.5\n");
  EXPECT_EQ(sil_error(mass), mass + ": [sil].mass: unknown key (did you mean [fsw].mass or [vehicle].mass?) (line 3)");
  const std::string seed = write_file("wrong_table_seed.toml", "[sensors]\nnoise = true\nseed = 7\n");
  EXPECT_EQ(sil_error(seed), seed + ": [sensors].seed: unknown key (did you mean [sil].seed?) (line 3)");
  const std::string top = write_file("outside_any_table.toml", "rate_hz = 10.0\n[sil]\nseed = 7\n");
  EXPECT_EQ(sil_error(top), top + ": rate_hz: unknown key (did you mean [sil].rate_hz or [fsw].rate_hz?) (line 1)");
  // The paper file's [pd] in a SIL file: the PD gains of the fsw are [fsw.pd].
  const std::string pd = write_file("paper_pd_in_sil.toml", "[pd]\nkd = 0.02\n");
  EXPECT_EQ(sil_error(pd), pd + ": [pd]: unknown table (did you mean [fsw.pd]?) (line 1)");
  // A SIL table in the paper file (its nearest paper tables, [pd] and [run], are both 3 edits away).
  const std::string paper = shipped_with("cho2013.toml", "\n[run]", "\n[sil]\nseed = 1\n[run]", "cho2013_with_sil.toml");
  EXPECT_EQ(paper_error(paper).find(paper + ": [sil]: unknown table (did you mean ["), 0u) << paper_error(paper);
}

TEST(ScenarioKeys, MisspelledKeyOfAFaultEntryNamesTheNearest) {
  const std::string path = write_file("fault_key.toml", "[[faults]]\nkind = \"sensor_dropout\"\nfollower = 1\n"
                                                        "start = 0.0\n\n[[faults]]\nkind = \"sensor_dropout\"\n"
                                                        "follower = 1\nstart = 5.0\nedn = 6.0\n");
  EXPECT_EQ(sil_error(path), path + ": [faults].edn: unknown key (did you mean [faults].end?) (line 10)");
  const std::string table = write_file("fault_table.toml", "[[fault]]\nkind = \"sensor_dropout\"\n");
  EXPECT_EQ(sil_error(table), table + ": [fault]: unknown table (did you mean [faults]?) (line 1)");
}

TEST(ScenarioKeys, TheFirstUnknownNameInTheFileIsReportedWithTheCountOfTheOthers) {
  // toml++ keeps keys sorted (alpha < zeta); the report follows the file's lines.
  const std::string path = write_file("two_unknown.toml", "[fsw]\nzeta = 1\nalpha = 0.002\nalpah = 2\n[sill]\n");
  EXPECT_EQ(sil_error(path), path + ": [fsw].zeta: unknown key (did you mean [fsw].beta?) (line 2) (and 2 more unknown)");
}

TEST(ScenarioKeys, VehicleWithoutReconfigurationIsRefused) {
  const std::string path = write_file("vehicle_alone.toml", "[vehicle]\nmass = 200.0\njz = 60.0\nbeta1 = 0.5\nbeta2 = -0.5\n");
  EXPECT_EQ(sil_error(path), path + ": [vehicle]: only read with [reconfiguration] (the two-thruster vehicle of "
                                    "[scenario].kind = \"reconfiguration\")");
}

// Every scenario file shipped in sim/scenarios has only accepted tables and keys (*_sil.toml as
// SIL scenarios, the others as paper files), and each SIL file's paper file loads.
TEST(ScenarioKeys, EveryShippedScenarioFileLoads) {
  int sil = 0, paper = 0;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    const std::string p = entry.path().string();
    if (entry.path().extension() != ".toml") continue;
    if (p.ends_with("_sil.toml")) {
      EXPECT_EQ(sil_error(p), "");
      ++sil;
    } else {
      EXPECT_EQ(paper_error(p), "");
      ++paper;
    }
  }
  EXPECT_EQ(sil, 4);
  EXPECT_EQ(paper, 1);
}

// A parser reading a key its table's schema does not list is a programming error, not a file
// error: the unknown-key check would have refused a file that gives it.
TEST(ScenarioKeys, ReadingAKeyOutsideTheSchemaIsALogicError) {
  constexpr std::string_view keys[] = {"kd", "kp"};
  const cfg::TableSchema schema{"fsw.pd", keys};
  const toml::table t = toml::parse("kd = 0.02\nki = 0.1\n");
  const cfg::TableReader r("f.toml", "fsw.pd", &t, &schema);
  EXPECT_EQ(r.optional_number("kd", cfg::non_negative()), std::optional<double>(0.02));
  EXPECT_THROW((void)r.optional_number("ki", cfg::non_negative()), std::logic_error);
}

}  // namespace
