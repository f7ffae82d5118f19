// Telecommand decoding and validation: ranges, mode preconditions, reasons.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io/dds/telecommand.hpp"

namespace fd = fsw::io::dds;
using fd::CommandKind;
using fd::Mode;
using fd::RejectReason;

namespace {
fd::Telecommand make(CommandKind k, double a0 = 0, double a1 = 0, double a2 = 0) {
  fd::Telecommand c{};
  c.cmd_id = 1;
  c.kind = k;
  c.args[0] = a0;
  c.args[1] = a1;
  c.args[2] = a2;
  return c;
}
fd::Verdict check(const fd::Telecommand& c, Mode m, bool reconfig = false) {
  return fd::validate_telecommand(c, fd::FlightState{m, reconfig});
}
}  // namespace

TEST(Telecommand, NoopAlwaysAccepted) {
  for (Mode m : {Mode::kBoot, Mode::kStandby, Mode::kKeep, Mode::kSafe}) {
    EXPECT_TRUE(check(make(CommandKind::kNoop), m).accepted);
  }
}

TEST(Telecommand, Rho0Range) {
  EXPECT_TRUE(check(make(CommandKind::kSetRho0, 1500.0), Mode::kKeep).accepted);
  EXPECT_TRUE(check(make(CommandKind::kSetRho0, 200.0), Mode::kKeep).accepted);
  EXPECT_TRUE(check(make(CommandKind::kSetRho0, 10000.0), Mode::kStandby).accepted);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, 50000.0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, 199.9), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, -1500.0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, std::nan("")), Mode::kKeep).reason, RejectReason::kNotFinite);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, std::numeric_limits<double>::infinity()), Mode::kKeep).reason,
            RejectReason::kNotFinite);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, 1500.0), Mode::kBoot).reason, RejectReason::kModePrecondition);
  EXPECT_EQ(check(make(CommandKind::kSetRho0, 1500.0), Mode::kReconfig, true).reason, RejectReason::kModePrecondition);
}

TEST(Telecommand, GainsMustBePositiveAndBounded) {
  EXPECT_TRUE(check(make(CommandKind::kSetGains, 0.002, 0.002), Mode::kKeep).accepted);
  EXPECT_EQ(check(make(CommandKind::kSetGains, 0.0, 0.002), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetGains, 0.002, -1.0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetGains, 2.0, 0.1), Mode::kKeep).reason, RejectReason::kOutOfRange);
}

TEST(Telecommand, ModeTransitions) {
  const double kStandby = 1, kKeep = 2, kReconfig = 3, kSafe = 4;
  EXPECT_TRUE(check(make(CommandKind::kSetMode, kKeep), Mode::kStandby).accepted);
  EXPECT_TRUE(check(make(CommandKind::kSetMode, kSafe), Mode::kKeep).accepted);
  EXPECT_TRUE(check(make(CommandKind::kSetMode, kStandby), Mode::kSafe).accepted);
  EXPECT_TRUE(check(make(CommandKind::kSetMode, kKeep), Mode::kKeep).accepted);  // no-op
  EXPECT_EQ(check(make(CommandKind::kSetMode, kKeep), Mode::kSafe).reason, RejectReason::kTransitionNotAllowed);
  EXPECT_EQ(check(make(CommandKind::kSetMode, kKeep), Mode::kBoot).reason, RejectReason::kModePrecondition);
  EXPECT_EQ(check(make(CommandKind::kSetMode, 0), Mode::kKeep).reason, RejectReason::kTransitionNotAllowed);
  EXPECT_EQ(check(make(CommandKind::kSetMode, kReconfig), Mode::kKeep).reason, RejectReason::kNotAvailable);
  EXPECT_TRUE(check(make(CommandKind::kSetMode, kReconfig), Mode::kKeep, true).accepted);
  EXPECT_EQ(check(make(CommandKind::kSetMode, 7), Mode::kKeep).reason, RejectReason::kUnknownMode);
  EXPECT_EQ(check(make(CommandKind::kSetMode, 1.5), Mode::kKeep).reason, RejectReason::kNotInteger);
}

TEST(Telecommand, BuiltInTransitionTable) {
  EXPECT_TRUE(fsw::interfaces::commanded_transition_allowed(Mode::kStandby, Mode::kKeep, false));
  EXPECT_FALSE(fsw::interfaces::commanded_transition_allowed(Mode::kSafe, Mode::kKeep, false));
  EXPECT_TRUE(fsw::interfaces::commanded_transition_allowed(Mode::kStandby, Mode::kReconfig, true));
  EXPECT_FALSE(fsw::interfaces::commanded_transition_allowed(Mode::kStandby, Mode::kReconfig, false));
  EXPECT_FALSE(fsw::interfaces::commanded_transition_allowed(Mode::kReconfig, Mode::kKeep, true));
  EXPECT_FALSE(fsw::interfaces::commanded_transition_allowed(Mode::kBoot, Mode::kStandby, true));
}

// The validator has no table of its own: for every pair of modes it accepts exactly the
// commanded transitions of fsw/interfaces/modes.hpp (or a request for the current mode).
TEST(Telecommand, FollowsTheOneModeTable) {
  for (bool avail : {false, true}) {
    for (const auto& from : fsw::interfaces::kModeTable) {
      for (const auto& to : fsw::interfaces::kModeTable) {
        const fd::FlightState st{from.mode, avail};
        const fd::Verdict v =
            fd::validate_telecommand(make(CommandKind::kSetMode, static_cast<double>(fsw::interfaces::mode_index(to.mode))), st);
        const bool same = from.mode == to.mode && to.mode != Mode::kBoot && (to.mode != Mode::kReconfig || avail);
        EXPECT_EQ(v.accepted, same || fsw::interfaces::commanded_transition_allowed(from.mode, to.mode, avail))
            << from.name << " -> " << to.name << " reconfig " << avail;
      }
    }
  }
  // BOOT is never left by command: the reason says the mode is the obstacle.
  EXPECT_EQ(fd::validate_telecommand(make(CommandKind::kSetMode, 4), fd::FlightState{Mode::kBoot, true}).reason,
            RejectReason::kModePrecondition);
}

TEST(Telecommand, ReconfigurationNeedsTheLawAndKeep) {
  EXPECT_EQ(check(make(CommandKind::kStartReconfig, 1000, 3600), Mode::kKeep).reason, RejectReason::kNotAvailable);
  EXPECT_TRUE(check(make(CommandKind::kStartReconfig, 1000, 3600), Mode::kKeep, true).accepted);
  EXPECT_TRUE(check(make(CommandKind::kStartReconfig, 1000, 3600), Mode::kStandby, true).accepted);
  EXPECT_EQ(check(make(CommandKind::kStartReconfig, 1000, 3600), Mode::kSafe, true).reason,
            RejectReason::kModePrecondition);
  EXPECT_EQ(check(make(CommandKind::kStartReconfig, 50, 3600), Mode::kKeep, true).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kStartReconfig, 1000, 10), Mode::kKeep, true).reason, RejectReason::kOutOfRange);
}

TEST(Telecommand, TargetRange) {
  EXPECT_TRUE(check(make(CommandKind::kSetTarget, 7e6, 0, 0), Mode::kKeep).accepted);
  EXPECT_EQ(check(make(CommandKind::kSetTarget, 2e9, 0, 0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kSetTarget, 0, std::nan(""), 0), Mode::kKeep).reason, RejectReason::kNotFinite);
}

TEST(Telecommand, UnknownKindRejected) {
  fd::Telecommand c = make(CommandKind::kNoop);
  c.kind = static_cast<CommandKind>(42);
  EXPECT_EQ(check(c, Mode::kKeep).reason, RejectReason::kUnknownKind);
}

TEST(Telecommand, DecodeChecksKindAndString) {
  formation_ground_Telecommand w{};
  w.spacecraft_id = 3;
  w.cmd_id = 99;
  w.kind = 2;
  w.args[0] = 1500.0;
  std::strcpy(w.origin, "console");
  fd::Telecommand c{};
  ASSERT_EQ(fd::decode_telecommand(w, &c), RejectReason::kNone);
  EXPECT_EQ(c.cmd_id, 99u);
  EXPECT_EQ(c.spacecraft_id, 3u);
  EXPECT_EQ(c.kind, CommandKind::kSetRho0);
  EXPECT_EQ(c.args[0], 1500.0);
  w.key_id = 77;
  w.seq = 123456789012345ULL;
  ASSERT_EQ(fd::decode_telecommand(w, &c), RejectReason::kNone);
  EXPECT_EQ(c.key_id, 77u);
  EXPECT_EQ(c.auth_seq, 123456789012345ULL);
  w.kind = static_cast<std::uint8_t>(CommandKind::kCount);
  EXPECT_EQ(fd::decode_telecommand(w, &c), RejectReason::kUnknownKind);
  w.kind = 0;
  std::memset(w.origin, 'x', sizeof w.origin);
  EXPECT_EQ(fd::decode_telecommand(w, &c), RejectReason::kMalformed);
}

TEST(Telecommand, RetireKeyTakesAKeyId) {
  for (const Mode m : {Mode::kBoot, Mode::kStandby, Mode::kKeep, Mode::kSafe}) {
    EXPECT_TRUE(check(make(CommandKind::kRetireKey, 12345), m).accepted);
  }
  EXPECT_EQ(check(make(CommandKind::kRetireKey, 0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kRetireKey, 4294967296.0), Mode::kKeep).reason, RejectReason::kOutOfRange);
  EXPECT_EQ(check(make(CommandKind::kRetireKey, 1.5), Mode::kKeep).reason, RejectReason::kNotInteger);
  EXPECT_EQ(check(make(CommandKind::kRetireKey, std::nan("")), Mode::kKeep).reason, RejectReason::kNotFinite);
}

TEST(Telecommand, EveryReasonHasText) {
  for (int r = 0; r < static_cast<int>(RejectReason::kCount); ++r) {
    EXPECT_STRNE(fd::to_string(static_cast<RejectReason>(r)), "unknown reason");
  }
}
