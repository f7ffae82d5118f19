// Bridge <-> ground link with real Cyclone DDS participants in one process. Runs only with the
// loopback-only configuration inside a network namespace (run_in_netns.sh); elsewhere it skips,
// so that it never puts DDS traffic on a real network.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/modes.hpp"
#include "io/dds/dds_bridge.hpp"
#include "executive/ground_service.hpp"
#include "io/dds/executive_link.hpp"
#include "io/dds/topics.hpp"
#include "link/ground_link.hpp"

namespace fd = fsw::io::dds;
using namespace std::chrono_literals;

namespace {

bool in_loopback_sandbox() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  return uri != nullptr && std::strstr(uri, "cyclonedds-loopback.xml") != nullptr;
}

#define REQUIRE_SANDBOX()                                                                     \
  if (!in_loopback_sandbox()) {                                                              \
    GTEST_SKIP() << "needs CYCLONEDDS_URI=<loopback config> in a network namespace "       \
                    "(ctest runs it through tests/ground/run_in_netns.sh)";                 \
  }

template <typename Pred>
bool wait_for(Pred p, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return p();
}

}  // namespace

TEST(DdsLink, TelemetryArrives) {
  REQUIRE_SANDBOX();
  fd::DdsBridge bridge(fd::BridgeConfig{});
  ASSERT_TRUE(bridge.start());
  ground::GroundLink link;
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1}, &err)) << err;
  std::vector<ground::Telemetry> got;
  // Best-effort: keep publishing until discovery has matched and samples flow.
  ASSERT_TRUE(wait_for([&] {
    fd::TelemetrySample s{};
    s.e1 = 12.5;
    s.mode = static_cast<std::uint8_t>(fsw::interfaces::Mode::kKeep);
    bridge.push_telemetry(s);
    link.poll([&](const ground::Telemetry& t) { got.push_back(t); }, [](const ground::Event&) {},
              [](const ground::CommandAck&) {});
    return got.size() >= 10;
  }, 10s));
  EXPECT_EQ(got.back().e1, 12.5);
  EXPECT_EQ(got.back().spacecraft_id, 1u);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_GT(got[i].seq, got[i - 1].seq);
  EXPECT_EQ(bridge.counters().write_errors, 0u);
}

TEST(DdsLink, PartitionNameIsTheSpacecraftId) {
  char name[fd::kPartitionNameSize];
  fd::spacecraft_partition(7, name);
  EXPECT_STREQ(name, "spacecraft-7");
  fd::spacecraft_partition(0xFFFFFFFFu, name);  // the widest id fits
  EXPECT_STREQ(name, "spacecraft-4294967295");
}

// Each spacecraft's samples are read in its own partition: the bridge of spacecraft 2 reaches a
// link expecting 1 and 2 as spacecraft 2; a writer in spacecraft 1's partition that claims
// spacecraft 2 is refused and counted, never handed on. A link expecting only 1 never sees 2.
TEST(DdsLink, SamplesClaimingAnotherPartitionsSpacecraftAreRefused) {
  REQUIRE_SANDBOX();
  fd::BridgeConfig bc{};
  bc.spacecraft_id = 2;
  fd::DdsBridge bridge(bc);
  ASSERT_TRUE(bridge.start());
  const dds_entity_t pp = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  ASSERT_GT(pp, 0);
  const dds_entity_t topic = dds_create_topic(pp, &formation_ground_Telemetry_desc, fd::kTelemetryTopic, nullptr, nullptr);
  dds_qos_t* q = fd::make_qos(fd::Endpoint::kTelemetryWriter);
  const dds_entity_t forger = dds_create_writer(fd::create_spacecraft_publisher(pp, 1), topic, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(forger, 0);
  ground::GroundLink link, only_one;
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1, 2}, &err)) << err;
  ASSERT_TRUE(only_one.open(0xFFFFFFFFu, {1}, &err)) << err;
  std::map<std::uint32_t, int> got, got_one;
  int forged = 0;
  ASSERT_TRUE(wait_for([&] {
    bridge.push_telemetry(fd::TelemetrySample{});
    formation_ground_Telemetry f{};
    f.spacecraft_id = 2;  // in spacecraft 1's partition
    if (dds_write(forger, &f) == DDS_RETCODE_OK) ++forged;
    link.poll([&](const ground::Telemetry& t) { ++got[t.spacecraft_id]; }, [](const ground::Event&) {},
              [](const ground::CommandAck&) {});
    only_one.poll([&](const ground::Telemetry& t) { ++got_one[t.spacecraft_id]; }, [](const ground::Event&) {},
                  [](const ground::CommandAck&) {});
    return got[2] >= 10 && link.partition_mismatches().telemetry >= 10;
  }, 10s));
  EXPECT_EQ(got.count(1), 0u);  // nothing from spacecraft 1's partition was taken as its own
  EXPECT_LE(link.partition_mismatches().telemetry, static_cast<std::uint64_t>(forged));
  EXPECT_EQ(link.partition_mismatches().events + link.partition_mismatches().acks, 0u);
  EXPECT_TRUE(got_one.empty());  // spacecraft 2's partition is not read; the forger's refused
  EXPECT_GE(only_one.partition_mismatches().telemetry, 1u);
  dds_delete(pp);
}

// A changed CRL makes the link recreate its participant and readers; what the old readers had
// already received is handed on first. Twenty samples wait in the reader when the CRL changes:
// the poll that reopens the link hands on all twenty (before, it reopened first and lost them).
TEST(DdsLink, ACrlReopenLosesNoSampleAlreadyReceived) {
  REQUIRE_SANDBOX();
  char crl[] = "/tmp/fsw-link-crl-XXXXXX";
  const int fd = mkstemp(crl);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(write(fd, "a", 1), 1);
  fd::DdsBridge bridge(fd::BridgeConfig{});
  ASSERT_TRUE(bridge.start());
  ground::GroundLink link;
  link.watch_crl(crl, 1);  // looked at on every poll
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1}, &err)) << err;
  int got = 0;
  auto poll = [&] {
    return link.poll([&](const ground::Telemetry&) { ++got; }, [](const ground::Event&) {},
                     [](const ground::CommandAck&) {});
  };
  ASSERT_TRUE(wait_for([&] {
    bridge.push_telemetry(fd::TelemetrySample{});
    (void)poll();
    return got >= 5;
  }, 10s));
  std::this_thread::sleep_for(200ms);  // what is in flight arrives, and is taken
  while (poll() > 0) {
  }
  const std::uint64_t w0 = bridge.counters().telemetry_written;
  for (int i = 0; i < 20; ++i) bridge.push_telemetry(fd::TelemetrySample{});
  ASSERT_TRUE(wait_for([&] { return bridge.counters().telemetry_written >= w0 + 20; }, 5s));
  std::this_thread::sleep_for(300ms);  // loopback delivery into the reader (microseconds; generous)
  ASSERT_EQ(pwrite(fd, "bb", 2, 0), 2);  // a new CRL: a new mtime
  struct timespec later[2] = {{0, UTIME_NOW}, {0, UTIME_NOW}};
  ASSERT_EQ(futimens(fd, later), 0);
  EXPECT_EQ(poll(), 20);
  EXPECT_EQ(link.crl_reloads(), 1u);
  close(fd);
  unlink(crl);
}

TEST(DdsLink, LateJoinerGetsRecentEvents) {
  REQUIRE_SANDBOX();
  fd::DdsBridge bridge(fd::BridgeConfig{});
  ASSERT_TRUE(bridge.start());
  for (int i = 0; i < 70; ++i) {
    const std::string text = "event " + std::to_string(i);
    ASSERT_TRUE(wait_for([&] { return bridge.push_event(fd::Severity::kInfo, i, text.c_str()); }, 1s));
  }
  ASSERT_TRUE(wait_for([&] { return bridge.counters().events_written == 70; }, 5s));
  // The ground link starts only now.
  ground::GroundLink link;
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1}, &err)) << err;
  std::vector<std::string> texts;
  wait_for([&] {
    link.poll([](const ground::Telemetry&) {}, [&](const ground::Event& e) { texts.emplace_back(e.text); },
              [](const ground::CommandAck&) {});
    return texts.size() >= static_cast<std::size_t>(fd::kEventHistory);
  }, 10s);
  ASSERT_EQ(texts.size(), static_cast<std::size_t>(fd::kEventHistory));  // the last 64 of 70
  EXPECT_EQ(texts.front(), "event 6");
  EXPECT_EQ(texts.back(), "event 69");
}

TEST(DdsLink, TelecommandRoundTripWithStages) {
  REQUIRE_SANDBOX();
  fd::DdsBridge bridge(fd::BridgeConfig{});
  ASSERT_TRUE(bridge.start());
  ground::GroundLink link;
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1}, &err)) << err;
  ASSERT_TRUE(wait_for([&] { return link.command_readers() > 0; }, 10s));
  formation_ground_Telecommand w{};
  w.spacecraft_id = 1;
  w.cmd_id = 4242;
  w.kind = static_cast<std::uint8_t>(fd::CommandKind::kSetRho0);
  w.args[0] = 50000.0;  // out of range
  std::strcpy(w.origin, "test");
  ASSERT_TRUE(link.send(w));
  fd::Telecommand c{};
  ASSERT_TRUE(wait_for([&] { return bridge.poll_telecommand(&c); }, 5s));
  EXPECT_EQ(c.cmd_id, 4242u);
  const fd::Verdict v = fd::validate_telecommand(c, fd::FlightState{fd::Mode::kKeep, false});
  ASSERT_FALSE(v.accepted);
  bridge.acknowledge(c, fd::Stage::kRejected, v.reason);
  std::vector<ground::CommandAck> acks;
  ASSERT_TRUE(wait_for([&] {
    link.poll([](const ground::Telemetry&) {}, [](const ground::Event&) {},
              [&](const ground::CommandAck& a) { acks.push_back(a); });
    return acks.size() >= 2;
  }, 5s));
  EXPECT_EQ(acks[0].stage, static_cast<std::uint8_t>(fd::Stage::kReceived));
  EXPECT_EQ(acks[1].stage, static_cast<std::uint8_t>(fd::Stage::kRejected));
  EXPECT_STREQ(acks[1].text, "argument out of range");
  EXPECT_EQ(acks[1].cmd_id, 4242u);
  // A malformed sample (unknown kind) is rejected by the bridge itself, never queued.
  w.cmd_id = 4243;
  w.kind = 99;
  ASSERT_TRUE(link.send(w));
  acks.clear();
  ASSERT_TRUE(wait_for([&] {
    link.poll([](const ground::Telemetry&) {}, [](const ground::Event&) {},
              [&](const ground::CommandAck& a) { if (a.cmd_id == 4243) acks.push_back(a); });
    return acks.size() >= 2;
  }, 5s));
  EXPECT_EQ(acks[1].stage, static_cast<std::uint8_t>(fd::Stage::kRejected));
  EXPECT_STREQ(acks[1].text, "unknown command");
  EXPECT_FALSE(bridge.poll_telecommand(&c));
}

// The executive's telecommand handling over real DDS (the DdsGroundPort): a console sends mode
// and rho0 commands, the control loop services them against a real GncCycle, and every
// command's stages come back.
TEST(ExecutiveLink, CommandsOverDdsWithStages) {
  REQUIRE_SANDBOX();
  fd::DdsBridge bridge(fd::BridgeConfig{});
  ASSERT_TRUE(bridge.start());
  ground::GroundLink link;
  std::string err;
  ASSERT_TRUE(link.open(0xFFFFFFFFu, {1}, &err)) << err;
  ASSERT_TRUE(wait_for([&] { return link.command_readers() > 0; }, 10s));
  fsw::executive::GncCycle gnc;
  gnc.init(fsw::executive::GncConfig{});  // STANDBY after init
  fd::DdsGroundPort port(&bridge);
  auto available = fsw::executive::CommandAvailability::for_cycle(gnc);
  available.set(fd::CommandKind::kSetGains, false);  // as if this executive had no gains to change
  fsw::executive::ExecutiveCounters health{};
  auto send = [&](std::uint64_t id, fd::CommandKind k, double a0, double a1 = 0.0) {
    formation_ground_Telecommand w{};
    w.spacecraft_id = 1;
    w.cmd_id = id;
    w.kind = static_cast<std::uint8_t>(k);
    w.args[0] = a0;
    w.args[1] = a1;
    std::strcpy(w.origin, "test");
    ASSERT_TRUE(link.send(w));
  };
  send(1, fd::CommandKind::kSetMode, 2.0);        // STANDBY -> KEEP: executed
  send(2, fd::CommandKind::kSetRho0, 1500.0);     // executed by the GNC cycle
  send(3, fd::CommandKind::kSetRho0, 50000.0);    // out of range: rejected, nothing changes
  send(4, fd::CommandKind::kSetGains, 0.01, 0.01);  // valid, but not available here
  send(5, fd::CommandKind::kSetMode, 3.0);        // RECONFIG: not available in this build
  std::map<std::uint64_t, std::vector<int>> stages;
  std::map<std::uint64_t, std::string> reasons;
  ASSERT_TRUE(wait_for([&] {
    fsw::executive::service_telecommands(&port, &gnc, available, 7, 0.0, &health);
    link.poll([](const ground::Telemetry&) {}, [](const ground::Event&) {}, [&](const ground::CommandAck& a) {
      stages[a.cmd_id].push_back(a.stage);
      if (a.text[0]) reasons[a.cmd_id] = a.text;
    });
    return stages.size() == 5 && stages[1].size() == 3 && stages[2].size() == 3 && stages[3].size() == 2 &&
           stages[4].size() == 2 && stages[5].size() == 2;
  }, 10s)) << [&] {
    std::ostringstream d;
    for (const auto& [id, st] : stages) {
      d << " cmd " << id << ":";
      for (int x : st) d << " " << x;
      d << " (" << reasons[id] << ")";
    }
    return d.str();
  }();
  EXPECT_EQ(stages[1], (std::vector<int>{0, 1, 3}));  // RECEIVED, ACCEPTED, EXECUTED
  EXPECT_EQ(stages[2], (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(stages[3], (std::vector<int>{0, 2}));     // RECEIVED, REJECTED
  EXPECT_EQ(reasons[3], "argument out of range");
  EXPECT_EQ(reasons[4], "function not available in this configuration");
  EXPECT_EQ(reasons[5], "function not available in this configuration");
  EXPECT_EQ(gnc.modes().mode(), fsw::executive::Mode::kKeep);
  EXPECT_EQ(gnc.rho0_commanded(), 1500.0);
  EXPECT_EQ(health.commands_accepted, 2u);
  EXPECT_EQ(health.commands_rejected, 3u);
}
