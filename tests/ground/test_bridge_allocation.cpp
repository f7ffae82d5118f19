// The control-thread side of the DDS bridge makes no heap allocation: push_telemetry,
// push_event, acknowledge and poll_telecommand on a bridge whose publisher thread is not
// running (the counter is process-wide, so no other thread may allocate during the count).
// The queue operations are the same whether or not the thread runs.
#include <gtest/gtest.h>

#include "io/dds/dds_bridge.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace fd = fsw::io::dds;

TEST(BridgeAllocation, ControlThreadCallsAreAllocationFree) {
  // With an authenticator: push_telemetry also reads its counters into the sample.
  static fsw::security::CommandAuthenticator auth;
  fd::BridgeConfig config{};
  config.auth = &auth;
  static fd::DdsBridge bridge(config);
  fd::TelemetrySample s{};
  s.e1 = 1.0;
  fd::Telecommand cmd{};
  cmd.cmd_id = 7;
  cmd.kind = fd::CommandKind::kSetRho0;
  fd::Telecommand out{};
  std::size_t ok = 0;
  constexpr std::size_t kPushes = 2 * fd::DdsBridge::kTelemetryDepth;  // past every queue's depth
  {
    fsw::test::AllocationScope scope;
    const std::size_t mallocs0 = fsw::test::malloc_call_count();
    for (std::size_t i = 0; i < kPushes; ++i) {
      ok += bridge.push_telemetry(s) ? 1u : 0u;
      ok += bridge.push_event(fd::Severity::kWarning, static_cast<double>(i), "a fairly long event text that is truncated if needed") ? 1u : 0u;
      ok += bridge.acknowledge(cmd, fd::Stage::kAccepted, fd::RejectReason::kNone) ? 1u : 0u;
      ok += bridge.poll_telecommand(&out) ? 1u : 0u;
      const fd::Verdict v = fd::validate_telecommand(cmd, fd::FlightState{fd::Mode::kKeep, false});
      ok += v.accepted ? 1u : 0u;
    }
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
  }
  // Queues are full after their depth: the rest was dropped and counted, not blocked on.
  const fd::BridgeCounters c = bridge.counters();
  EXPECT_EQ(c.telemetry_dropped, kPushes - fd::DdsBridge::kTelemetryDepth);
  EXPECT_EQ(c.events_dropped, kPushes - fd::DdsBridge::kEventDepth);
  EXPECT_EQ(c.acks_dropped, kPushes - fd::DdsBridge::kAckDepth);
  EXPECT_GT(ok, 0u);
}

TEST(BridgeAllocation, CounterSeesAllocations) {
  // The counting operator new is really in place (guards against a vacuous 0 above).
  fsw::test::AllocationScope scope;
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  auto* p = new int(3);
  EXPECT_EQ(*p, 3);
  delete p;
  EXPECT_GE(scope.allocations(), 1u);
  EXPECT_GE(fsw::test::malloc_call_count() - mallocs0, 1u);
}
