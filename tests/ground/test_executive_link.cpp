// The executive glue: telemetry filled from a real GncCycle and scheduler, without heap
// allocation; mode events formatted into bridge events; allocation-free servicing when the
// command queue is empty. (Commands over real DDS: test_dds_link.cpp, ExecutiveLink.*)
#include <gtest/gtest.h>

#include "io/dds/executive_link.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace fd = fsw::io::dds;
namespace ex = fsw::executive;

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
  fd::ExecutiveHealth h{};
  h.can_tx_errors = 3;
  h.commands_rejected = 2;
  fd::TelemetrySample s{};
  {
    fsw::test::AllocationScope scope;
    const std::size_t mallocs0 = fsw::test::malloc_call_count();
    fd::fill_telemetry(out, gnc, sch, h, &s);
    EXPECT_EQ(scope.allocations(), 0u);
    EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
  }
  EXPECT_EQ(s.step, 42);
  EXPECT_EQ(s.t, 4.2);
  EXPECT_EQ(s.mode, static_cast<std::uint8_t>(ex::Mode::kKeep));
  EXPECT_EQ(s.e1, 1.5);
  EXPECT_EQ(s.e2, -0.5);
  EXPECT_EQ(s.force_eci[2], 3e-3);
  EXPECT_EQ(s.torque_body[1], 2e-6);
  EXPECT_EQ(s.separation[0], 0.1);
  EXPECT_EQ(s.separation_rank, 2);
  EXPECT_EQ(s.thrust_n[11], 1.1e-3);
  EXPECT_EQ(s.rho0, 1750.0);
  EXPECT_EQ(s.alpha, 0.003);
  EXPECT_EQ(s.beta, 0.004);
  EXPECT_EQ(s.can_tx_errors, 3u);
  EXPECT_EQ(s.commands_rejected, 2u);
  EXPECT_EQ(s.mode_changes, gnc.modes().transitions());
}

TEST(ExecutiveLink, ServicingAndEventsAreAllocationFree) {
  static fd::DdsBridge bridge(fd::BridgeConfig{});  // not started: queues only
  static ex::GncCycle gnc;
  gnc.init(ex::GncConfig{});
  fd::ExecutiveHealth h{};
  ex::ModeEvent e{};
  e.from = ex::Mode::kKeep;
  e.to = ex::Mode::kSafe;
  e.reason = ex::ModeReason::kStaleSensor;
  e.cycle = 12345;
  fsw::test::AllocationScope scope;
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(fd::service_telecommands(&bridge, &gnc.modes(), fd::ParameterHooks{}, 1, &h), 0);
    fd::push_mode_event(&bridge, e, 1.0);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
}
