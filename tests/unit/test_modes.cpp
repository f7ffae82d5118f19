// The one mode table (fsw/interfaces/modes.hpp) against two independent truths: the CAN DBC's
// Mode value tables (what the thruster drive, cantools and ground-report decode) and the
// transition matrix the design states (docs/sil.md, "Modes"), written out here by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "interfaces/modes.hpp"

namespace fi = fsw::interfaces;

namespace {

// Every VAL_ table of the Mode signal in the DBC: message id -> (code -> name).
std::map<int, std::map<int, std::string>> dbc_mode_tables() {
  std::ifstream f(FSW_DBC_FILE);
  std::map<int, std::map<int, std::string>> out;
  std::string line;
  const std::regex head(R"(^VAL_ (\d+) Mode (.*);)");
  const std::regex pair(R"((\d+) \"([^\"]*)\")");
  while (std::getline(f, line)) {
    std::smatch m;
    if (!std::regex_search(line, m, head)) continue;
    const std::string rest = m[2];
    auto& t = out[std::stoi(m[1])];
    for (std::sregex_iterator it(rest.begin(), rest.end(), pair), end; it != end; ++it) {
      t[std::stoi((*it)[1])] = (*it)[2];
    }
  }
  return out;
}

}  // namespace

TEST(Modes, NamesAndCodesMatchEveryDbcValueTable) {
  const auto tables = dbc_mode_tables();
  ASSERT_EQ(tables.size(), 7u);  // FSW_HEARTBEAT and THR_CMD_0..5
  for (const auto& [id, t] : tables) {
    ASSERT_EQ(t.size(), fi::kModeCount) << "message " << id;
    for (const auto& [code, name] : t) {
      ASSERT_TRUE(fi::is_valid_mode_code(static_cast<std::uint64_t>(code)));
      EXPECT_EQ(name, fi::mode_name(static_cast<fi::Mode>(code))) << "message " << id;
      fi::Mode back{};
      ASSERT_TRUE(fi::mode_from_name(name, &back));
      EXPECT_EQ(fi::mode_index(back), static_cast<std::size_t>(code));
    }
  }
  EXPECT_FALSE(fi::is_valid_mode_code(fi::kModeCount));
  EXPECT_STREQ(fi::mode_name(static_cast<fi::Mode>(7)), "?");
}

TEST(Modes, TransitionTableIsTheDesignedMatrix) {
  using M = fi::Mode;
  // from -> destinations, as the design states them.
  const std::map<M, std::vector<M>> designed = {
      {M::kBoot, {M::kStandby, M::kSafe}},
      {M::kStandby, {M::kKeep, M::kReconfig, M::kSafe}},
      {M::kKeep, {M::kStandby, M::kReconfig, M::kSafe}},
      {M::kReconfig, {M::kStandby, M::kSafe}},
      {M::kSafe, {M::kStandby}},
  };
  int allowed = 0;
  for (const auto& [from, tos] : designed) {
    for (std::size_t c = 0; c < fi::kModeCount; ++c) {
      const auto to = static_cast<M>(c);
      const bool want = std::find(tos.begin(), tos.end(), to) != tos.end();
      EXPECT_EQ(fi::transition_in_table(from, to), want) << fi::mode_name(from) << " -> " << fi::mode_name(to);
      EXPECT_EQ(fi::transition_allowed(from, to, false), want && to != M::kReconfig);
      // The ground never commands BOOT in or out.
      EXPECT_EQ(fi::commanded_transition_allowed(from, to, true), want && from != M::kBoot);
      allowed += want ? 1 : 0;
    }
  }
  EXPECT_EQ(allowed, 11);
}

TEST(Modes, ParameterChangesOnlyWhereTheLawAcceptsThem) {
  EXPECT_FALSE(fi::accepts_parameter_changes(fi::Mode::kBoot));
  EXPECT_TRUE(fi::accepts_parameter_changes(fi::Mode::kStandby));
  EXPECT_TRUE(fi::accepts_parameter_changes(fi::Mode::kKeep));
  EXPECT_FALSE(fi::accepts_parameter_changes(fi::Mode::kReconfig));
  EXPECT_TRUE(fi::accepts_parameter_changes(fi::Mode::kSafe));
}

TEST(Modes, OperatorWordsRoundTripAndBootIsNotCommandable) {
  for (const fi::ModeInfo& i : fi::kModeTable) {
    if (i.command_word == nullptr) {
      EXPECT_EQ(i.mode, fi::Mode::kBoot);
      continue;
    }
    fi::Mode m{};
    ASSERT_TRUE(fi::mode_from_name(i.command_word, &m));
    EXPECT_EQ(m, i.mode);
  }
  fi::Mode m{};
  EXPECT_FALSE(fi::mode_from_name("boot", &m));
  EXPECT_FALSE(fi::mode_from_name("kept", &m));
}
