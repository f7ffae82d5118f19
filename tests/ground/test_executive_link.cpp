// The executive's ground-link handling (executive/ground_service.hpp) and the DDS ground port
// (io/dds/executive_link.hpp): telemetry filled from a real GncCycle and scheduler, without heap
// allocation; mode events formatted into ground events; allocation-free servicing, with the
// command queue empty and with telecommands of every parameter kind. (Commands over real DDS:
// test_dds_link.cpp, ExecutiveLink.*)
#include <gtest/gtest.h>

#include <cstring>

#include "executive/ground_service.hpp"
#include "io/dds/executive_link.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace fd = fsw::io::dds;
namespace ex = fsw::executive;
namespace fi = fsw::interfaces;

namespace {

// In memory: a fixed list of telecommands to hand out; acks and events counted.
class MemoryPort final : public fi::GroundPort {
 public:
  static constexpr std::size_t kMax = 8;
  std::array<fi::Telecommand, kMax> commands{};
  std::size_t queued = 0, next = 0;
  std::size_t telemetry = 0, events = 0, acks = 0;
  fi::GroundEvent last_event{};
  bool publish_telemetry(const fi::TelemetrySample&) noexcept override { return ++telemetry, true; }
  bool publish_event(const fi::GroundEvent& e) noexcept override {
    last_event = e;
    return ++events, true;
  }
  bool poll_telecommand(fi::Telecommand* out) noexcept override {
    if (next >= queued) return false;
    *out = commands[next++];
    return true;
  }
  fi::CommandOutcome last_outcome{};
  bool acknowledge(const fi::Telecommand&, const fi::CommandOutcome& o) noexcept override {
    last_outcome = o;
    return ++acks, true;
  }
  void push(fi::CommandKind k, double a0, double a1 = 0.0, double a2 = 0.0) {
    fi::Telecommand c{};
    c.cmd_id = queued + 1;
    c.kind = k;
    c.args = {a0, a1, a2, 0.0, 0.0, 0.0};
    commands[queued++] = c;
  }
};

}  // namespace

TEST(ExecutiveLink, FillsTelemetryFromTheCycle) {
  static ex::GncCycle gnc;
  ex::GncConfig cfg{};
  cfg.fk.rho0 = 1750.0;
  cfg.fk.gains[0] = {0.003, 0.004};
  cfg.initial_mode = ex::Mode::kKeep;
  gnc.init(cfg);
  static ex::CycleOutput out{};
  out.step = 42;
  out.t = 4.2;
  out.law.errors.e1 = 1.5;
  out.law.errors.e2 = -0.5;
  out.law.errors.e3_deg = 0.01;
  out.law.errors.e4 = 1e-9;
  out.force_eci = fsw::gnc::Vec3(1e-3, 2e-3, 3e-3);
  out.torque_body = fsw::gnc::Vec3(1e-6, 2e-6, 3e-6);
  out.law.separation = fsw::gnc::Vec3(0.1, 0.2, 0.3);
  out.law.separation_rank = 2;
  for (std::size_t i = 0; i < 12; ++i) out.command.thrust_n[i] = 1e-4 * static_cast<double>(i);
  ex::RateGroupScheduler sch(100000000);
  ex::ExecutiveCounters h{};
  h.can_tx_errors = 3;
  h.commands_rejected = 2;
  fi::TelemetrySample s{};
  fd::TelemetrySample w{};
  {
    fsw::test::AllocationScope scope;
    const std::size_t mallocs0 = fsw::test::malloc_call_count();
    ex::fill_telemetry(out, gnc, sch, h, &s);
    fd::to_wire(s, &w);
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
  }
  {  // what goes on the wire
    const fd::TelemetrySample& x = w;
    EXPECT_EQ(x.step, 42);
    EXPECT_EQ(x.t, 4.2);
    EXPECT_EQ(x.mode, static_cast<std::uint8_t>(ex::Mode::kKeep));
    EXPECT_EQ(x.e1, 1.5);
    EXPECT_EQ(x.e2, -0.5);
    EXPECT_EQ(x.force_eci[2], 3e-3);
    EXPECT_EQ(x.torque_body[1], 2e-6);
    EXPECT_EQ(x.separation[0], 0.1);
    EXPECT_EQ(x.separation_rank, 2);
    EXPECT_EQ(x.thrust_n[11], 1.1e-3);
    EXPECT_EQ(x.rho0, 1750.0);
    EXPECT_EQ(x.alpha, 0.003);
    EXPECT_EQ(x.beta, 0.004);
    EXPECT_EQ(x.can_tx_errors, 3u);
    EXPECT_EQ(x.commands_rejected, 2u);
    EXPECT_EQ(x.mode_changes, gnc.modes().transitions());
  }
}

TEST(ExecutiveLink, ServicingAndEventsAreAllocationFree) {
  static fd::DdsBridge bridge(fd::BridgeConfig{});  // not started: queues only
  static fd::DdsGroundPort port(&bridge);
  static ex::GncCycle gnc;
  gnc.init(ex::GncConfig{});
  const auto available = ex::CommandAvailability::for_cycle(gnc);
  ex::ExecutiveCounters h{};
  ex::ModeEvent e{};
  e.from = ex::Mode::kKeep;
  e.to = ex::Mode::kSafe;
  e.reason = ex::ModeReason::kStaleSensor;
  e.cycle = 12345;
  fsw::test::AllocationScope scope;
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(ex::service_telecommands(&port, &gnc, available, 1, 1.0, &h), 0);
    ex::publish_mode_event(&port, e, 1.0);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
}

TEST(ExecutiveLink, TelecommandsAreAppliedWithTheirEventsWithoutAllocating) {
  static MemoryPort port;
  static ex::GncCycle gnc;
  ex::GncConfig cfg{};
  cfg.fk.rho0 = 2000.0;
  gnc.init(cfg);  // STANDBY: parameters may be changed
  const auto available = ex::CommandAvailability::for_cycle(gnc);
  port.push(fi::CommandKind::kSetRho0, 1500.0);
  port.push(fi::CommandKind::kSetGains, 0.01, 0.02);
  port.push(fi::CommandKind::kSetTarget, 1.0, 2.0, 3.0);
  port.push(fi::CommandKind::kSetRho0, 50000.0);       // out of range: rejected
  port.push(fi::CommandKind::kStartReconfig, 1000.0, 9000.0);  // no vehicle: not available
  port.push(fi::CommandKind::kSetMode, static_cast<double>(fi::mode_index(ex::Mode::kKeep)));  // STANDBY -> KEEP
  ex::ExecutiveCounters h{};
  int handled = 0;
  {
    fsw::test::AllocationScope scope;
    const std::size_t mallocs0 = fsw::test::malloc_call_count();
    handled += ex::service_telecommands(&port, &gnc, available, 1, 3.5, &h);
    handled += ex::service_telecommands(&port, &gnc, available, 2, 3.6, &h);
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
  }
  EXPECT_EQ(handled, 6);
  EXPECT_EQ(h.commands_accepted, 4u);
  EXPECT_EQ(h.commands_rejected, 2u);
  EXPECT_EQ(port.acks, 4u * 2u + 2u);
  EXPECT_EQ(port.events, 3u);  // rho0, gains, target
  EXPECT_STREQ(port.last_event.text.data(), "pointing target: leader centre + (1.0, 2.0, 3.0) m ECI");
  EXPECT_EQ(gnc.rho0_commanded(), 1500.0);
  EXPECT_EQ(gnc.config().fk.gains[0].alpha, 0.01);
  EXPECT_EQ(gnc.modes().mode(), ex::Mode::kKeep);
}

// Key management belongs to the link's authenticator: a RETIRE_KEY that reached the executive
// (e.g. through another port) is rejected "not available" and changes nothing.
TEST(ExecutiveLink, RetireKeyIsNotTheExecutives) {
  static MemoryPort port;
  static ex::GncCycle gnc;
  gnc.init(ex::GncConfig{});
  port.push(fi::CommandKind::kRetireKey, 12345.0);
  ex::ExecutiveCounters h{};
  EXPECT_EQ(ex::service_telecommands(&port, &gnc, ex::CommandAvailability::for_cycle(gnc), 1, 1.0, &h), 1);
  EXPECT_EQ(h.commands_rejected, 1u);
  EXPECT_EQ(port.last_outcome.stage, fi::Stage::kRejected);
  EXPECT_EQ(port.last_outcome.reason, fi::RejectReason::kNotAvailable);
}
