// can-monitor's decoder on the loopback CAN transport: command sets, heartbeats, sequence gaps,
// bad checksums and incomplete sets.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "can_monitor/can_monitor.hpp"
#include "io/loopback_can.hpp"

namespace bus = fsw::interfaces::can;
using fsw::io::CanFrame;

namespace {

void send_set(fsw::io::LoopbackCanEndpoint& tx, std::uint8_t seq, std::size_t frames = bus::kThrCmdFrames,
              bool corrupt_first = false) {
  fsw::io::ThrusterCommand c{};
  c.seq = seq;
  c.mode = fsw::interfaces::Mode::kKeep;
  for (std::size_t i = 0; i < bus::kNumThrusters; ++i) c.thrust_n[i] = 0.001 * static_cast<double>(i % 5);
  std::array<CanFrame, bus::kThrCmdFrames> f{};
  ASSERT_EQ(fsw::io::encode_thruster_command(c, &f), fsw::io::CodecStatus::kOk);
  if (corrupt_first) f[0].data[0] ^= 0x01;
  for (std::size_t i = 0; i < frames; ++i) ASSERT_EQ(tx.send(f[i]), fsw::io::TxStatus::kOk);
}

std::vector<std::string> drain(fsw::io::LoopbackCanEndpoint& rx, ground::CanMonitor& m) {
  std::vector<std::string> lines;
  CanFrame f{};
  while (rx.receive(&f, 0) == fsw::io::RxStatus::kFrame) {
    const std::string l = m.on_frame(f);
    if (!l.empty()) lines.push_back(l);
  }
  return lines;
}

}  // namespace

TEST(CanMonitor, DecodesCompleteSetsInOrder) {
  fsw::io::LoopbackCanBus b;
  ground::CanMonitor m;
  for (std::uint8_t s = 0; s < 20; ++s) {
    send_set(b.endpoint(0), static_cast<std::uint8_t>(s % 16));
    drain(b.endpoint(1), m);
  }
  EXPECT_EQ(m.counters().sets_complete, 20u);
  EXPECT_EQ(m.counters().seq_gaps, 0u);
  EXPECT_EQ(m.counters().bad_crc, 0u);
}

TEST(CanMonitor, FlagsSequenceGap) {
  fsw::io::LoopbackCanBus b;
  ground::CanMonitor m;
  send_set(b.endpoint(0), 3);
  drain(b.endpoint(1), m);
  send_set(b.endpoint(0), 6);  // 4 and 5 missing
  const auto lines = drain(b.endpoint(1), m);
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.back().find("GAP: 2 set(s) missing"), std::string::npos) << lines.back();
  EXPECT_EQ(m.counters().seq_gaps, 2u);
  send_set(b.endpoint(0), 15);  // 7..14 missing
  drain(b.endpoint(1), m);
  EXPECT_EQ(m.counters().seq_gaps, 10u);
  // Wrap-around 15 -> 0 is not a gap.
  send_set(b.endpoint(0), 0);
  drain(b.endpoint(1), m);
  EXPECT_EQ(m.counters().seq_gaps, 10u);
}

TEST(CanMonitor, FlagsBadChecksumAndIncompleteSet) {
  fsw::io::LoopbackCanBus b;
  ground::CanMonitor m;
  send_set(b.endpoint(0), 1, bus::kThrCmdFrames, /*corrupt_first=*/true);
  auto lines = drain(b.endpoint(1), m);
  EXPECT_EQ(m.counters().bad_crc, 1u);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().rfind("BAD-CRC 100#", 0), 0u) << lines.front();
  EXPECT_EQ(m.counters().sets_complete, 0u);
  send_set(b.endpoint(0), 2);  // the partial set 1 is abandoned
  lines = drain(b.endpoint(1), m);
  EXPECT_EQ(m.counters().sets_incomplete, 1u);
  EXPECT_EQ(m.counters().sets_complete, 1u);
}

TEST(CanMonitor, HeartbeatGaps) {
  fsw::io::LoopbackCanBus b;
  ground::CanMonitor m;
  for (std::uint8_t s : {std::uint8_t{254}, std::uint8_t{255}, std::uint8_t{0}, std::uint8_t{3}}) {
    fsw::io::Heartbeat hb{};
    hb.cycle = s;
    hb.mode = fsw::interfaces::Mode::kKeep;
    hb.seq = s;
    CanFrame f{};
    ASSERT_EQ(fsw::io::encode_heartbeat(hb, &f), fsw::io::CodecStatus::kOk);
    b.endpoint(0).send(f);
  }
  const auto lines = drain(b.endpoint(1), m);
  EXPECT_EQ(m.counters().heartbeats, 4u);
  EXPECT_EQ(m.counters().heartbeat_gaps, 2u);
  EXPECT_NE(lines.back().find("GAP: 2 heartbeat(s) missing"), std::string::npos);
}

// An extended frame is not the standard frame of the same number, and a remote frame carries no
// data: each line says which it is, as candump writes them (8 hex digits for a 29-bit id, "R").
TEST(CanMonitor, ExtendedRemoteAndErrorFramesAreShownAsSuch) {
  ground::CanMonitor m;
  CanFrame f{};
  f.id = bus::kHeartbeatId;
  f.extended = true;
  f.dlc = 2;
  f.data[0] = 0xAB;
  f.data[1] = 0xCD;
  char want[64];
  std::snprintf(want, sizeof want, "UNKNOWN %08X#ABCD (1 so far)", bus::kHeartbeatId);
  EXPECT_EQ(m.on_frame(f), want);
  f.extended = false;
  f.id = 0x7FF;
  EXPECT_EQ(m.on_frame(f), "UNKNOWN 7FF#ABCD (2 so far)");
  f.id = bus::kHeartbeatId;
  f.remote = true;
  std::snprintf(want, sizeof want, "MALFORMED %03X#R (FSW_HEARTBEAT: ", bus::kHeartbeatId);
  EXPECT_EQ(m.on_frame(f).rfind(want, 0), 0u);
  f.remote = false;
  f.error = true;
  std::snprintf(want, sizeof want, "MALFORMED %03X#ABCD ERROR-FRAME (FSW_HEARTBEAT: ", bus::kHeartbeatId);
  EXPECT_EQ(m.on_frame(f).rfind(want, 0), 0u);
  EXPECT_EQ(m.counters().unknown_ids, 2u);
  EXPECT_EQ(m.counters().malformed, 2u);
  EXPECT_EQ(m.counters().heartbeats, 0u);
}

// A flood of bad frames (another node on the bus, a forger) is counted frame by frame, but its
// lines are bounded as the console's rejections are: the first ten of a kind, then every
// thousandth, each with the count so far, so that the good traffic stays readable.
TEST(CanMonitor, AFloodOfBadFramesIsCountedEveryFrameAndShownBounded) {
  ground::CanMonitor m;
  std::vector<std::string> lines;
  CanFrame unknown{};
  unknown.id = 0x7FF;
  unknown.dlc = 8;
  CanFrame malformed{};
  malformed.id = bus::kHeartbeatId;
  malformed.dlc = 3;
  for (int i = 0; i < 5000; ++i) {
    for (const CanFrame& f : {unknown, malformed}) {
      const std::string l = m.on_frame(f);
      if (!l.empty()) lines.push_back(l);
    }
  }
  EXPECT_EQ(m.counters().unknown_ids, 5000u);
  EXPECT_EQ(m.counters().malformed, 5000u);
  ASSERT_EQ(lines.size(), 2u * (10u + 5u));
  EXPECT_EQ(lines[0], "UNKNOWN 7FF#0000000000000000 (1 so far)");
  EXPECT_EQ(lines[18], "UNKNOWN 7FF#0000000000000000 (10 so far)");
  EXPECT_EQ(lines[20], "UNKNOWN 7FF#0000000000000000 (1000 so far)");
  EXPECT_EQ(lines.back().rfind("MALFORMED ", 0), 0u);
  EXPECT_NE(lines.back().find("(5000 so far)"), std::string::npos) << lines.back();
  // A good heartbeat after the flood is shown at once.
  fsw::io::Heartbeat hb{};
  hb.mode = fsw::interfaces::Mode::kKeep;
  CanFrame f{};
  ASSERT_EQ(fsw::io::encode_heartbeat(hb, &f), fsw::io::CodecStatus::kOk);
  EXPECT_EQ(m.on_frame(f).rfind("HEARTBEAT cycle=0 mode=KEEP", 0), 0u);
}
