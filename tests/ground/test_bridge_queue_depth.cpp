// The flight telemetry queue rides out the longest interval between two passes of the bridge
// thread measured on this 2-core host under load, at the highest sample rate measured, without
// a drop; beyond it every drop is counted. Numbers (fsw exit line, console summary):
//   tests/sil/sil_run.sh --console --insecure --fsw-arg --telemetry-every --fsw-arg 1
//     -- --noise 0 --duration-periods 0.3
// idle: 25.4 kHz of telemetry at the console; beside two CPU-bound processes:
// drain_interval_max up to 24.7 ms, and with the former depth of 64 telemetry_dropped 81 to 931
// of 18158 per run. The bridge is not started here: its queue is filled as during such a stall.
#include <gtest/gtest.h>

#include "io/dds/dds_bridge.hpp"

namespace fd = fsw::io::dds;

namespace {

constexpr double kSilRateHz = 25.4e3;     // a sample every step, lockstep SIL, idle host
constexpr double kLongestIntervalS = 24.7e-3;  // between two passes, two CPU-bound processes beside

TEST(BridgeQueueDepth, TheMeasuredStallAtTheMeasuredRateDropsNothing) {
  static fd::DdsBridge bridge(fd::BridgeConfig{});
  const auto made = static_cast<std::size_t>(kSilRateHz * kLongestIntervalS) + 1;  // 628
  fd::TelemetrySample s{};
  std::size_t queued = 0;
  for (std::size_t i = 0; i < made; ++i) queued += bridge.push_telemetry(s) ? 1u : 0u;
  EXPECT_EQ(queued, made);
  EXPECT_EQ(bridge.counters().telemetry_dropped, 0u);
}

TEST(BridgeQueueDepth, BeyondTheDepthEveryDropIsCounted) {
  static fd::DdsBridge bridge(fd::BridgeConfig{});
  fd::TelemetrySample s{};
  std::size_t queued = 0;
  for (std::size_t i = 0; i < fd::DdsBridge::kTelemetryDepth + 7; ++i) queued += bridge.push_telemetry(s) ? 1u : 0u;
  EXPECT_EQ(queued, fd::DdsBridge::kTelemetryDepth);
  EXPECT_EQ(bridge.counters().telemetry_dropped, 7u);
}

}  // namespace
