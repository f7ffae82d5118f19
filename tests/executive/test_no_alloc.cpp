// The control path makes no heap allocation after initialisation: global operator new/delete
// are replaced by counting versions and every malloc call from the program's own objects is
// counted (tests/support, fsw_count_allocations), Eigen's run-time malloc check is switched off
// (EIGEN_RUNTIME_NO_MALLOC is defined by fsw_gnc), and N and 2N closed-loop cycles must both
// allocate nothing. Works under ASan too. The counters are process-wide: this test runs no
// other thread while counting (the in-process LCM provider, memq, has none).
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "executive/executive.hpp"
#include "interfaces/ground_port.hpp"
#include "io/dds/dds_bridge.hpp"
#include "io/dds/executive_link.hpp"
#include "io/lcm_can_transport.hpp"
#include "io/loopback_can.hpp"
#include "sil_fixture.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace {

long heap_events() {
  return static_cast<long>(fsw::test::allocation_count() + fsw::test::malloc_call_count());
}

struct Loop {
  fsw::sim::Cho2013Scenario sc = fsw::test::paper_scenario();
  fsw::sim::PlantState state = fsw::test::initial_plant_state(sc);
  fsw::executive::GncCycle gnc;
  fsw::executive::CycleOutput out;
  fsw::io::LoopbackCanBus bus;
  fsw::io::ThrusterCommandAssembler assembler;
  std::int64_t step = 0;
  std::uint32_t complete = 0;

  Loop() { gnc.init(fsw::test::gnc_config(sc)); }
  // The sensor packets are prepared outside the counted region (they are the plant's work).
  void run(int cycles, std::vector<formation_sensor_t>* packets) {
    Eigen::internal::set_is_malloc_allowed(false);
    for (int i = 0; i < cycles; ++i, ++step) {
      (void)gnc.offer_sensor((*packets)[static_cast<std::size_t>(i)], step * gnc.config().base_period_ns);
      gnc.step(static_cast<std::uint64_t>(step), &out);
      for (const auto& f : out.frames) (void)bus.endpoint(0).send(f);
      fsw::io::CanFrame f{};
      while (bus.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
        if (assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete) ++complete;
      }
    }
    Eigen::internal::set_is_malloc_allowed(true);
  }
  std::vector<formation_sensor_t> packets(int cycles) {
    std::vector<formation_sensor_t> v;
    v.reserve(static_cast<std::size_t>(cycles));
    for (int i = 0; i < cycles; ++i) v.push_back(fsw::test::sensor_from(state, step + i, 0.1));
    return v;
  }
};

TEST(NoAllocation, TheCountersSeeAllocations) {
  const long before = heap_events();
  void* p = ::operator new(16);  // a direct call: the compiler may not elide it
  ::operator delete(p);
  void* volatile q = std::malloc(16);
  std::free(q);
  EXPECT_GE(heap_events() - before, 2);
}

TEST(NoAllocation, GncCycleOverNAnd2NCycles) {
  constexpr int kN = 500;
  Loop loop;
  auto warm = loop.packets(1);
  loop.run(1, &warm);  // first cycle after init: still initialisation
  auto p1 = loop.packets(kN);
  const long a0 = heap_events();
  loop.run(kN, &p1);
  const long n1 = heap_events() - a0;
  auto p2 = loop.packets(2 * kN);
  const long a1 = heap_events();
  loop.run(2 * kN, &p2);
  const long n2 = heap_events() - a1;
  EXPECT_EQ(n1, 0) << "allocations in " << kN << " cycles";
  EXPECT_EQ(n2, 0) << "allocations in " << 2 * kN << " cycles";
  EXPECT_EQ(loop.complete, static_cast<std::uint32_t>(3 * kN + 1));
  EXPECT_EQ(loop.gnc.counters().gnc_failures, 0u);
}

TEST(NoAllocation, CommandedParameterChangesInTheCycle) {
  // Telecommanded rho0, gains and target changes are applied on the control thread and then
  // followed along their profiles: neither the setters nor the cycles after them allocate.
  constexpr int kN = 300;
  Loop loop;
  auto warm = loop.packets(1);
  loop.run(1, &warm);
  auto p1 = loop.packets(kN);
  auto p2 = loop.packets(2 * kN);
  const long a0 = heap_events();
  EXPECT_TRUE(loop.gnc.set_rho0(1900.0));
  EXPECT_TRUE(loop.gnc.set_gains(0.003, 0.003));
  EXPECT_TRUE(loop.gnc.set_target_offset(fsw::gnc::Vec3(0.0, 0.0, 50.0)));
  loop.run(kN, &p1);
  const long n1 = heap_events() - a0;
  const long a1 = heap_events();
  EXPECT_TRUE(loop.gnc.set_rho0(1800.0));  // a new goal in the middle of the first change
  loop.run(2 * kN, &p2);
  const long n2 = heap_events() - a1;
  EXPECT_EQ(n1, 0);
  EXPECT_EQ(n2, 0);
  EXPECT_TRUE(loop.gnc.rho0_changing());
  EXPECT_LT(loop.gnc.config().fk.rho0, 2000.0);
  EXPECT_EQ(loop.gnc.counters().gnc_failures, 0u);
}

// The whole executive tick -- LCM dispatch into the inboxes, validation, rate groups, law,
// CAN frames, status encoding and publication -- on an in-process LCM (memq). Only the tick is
// counted; the test's own publication of the sensor packets is not. (memq itself, inside
// liblcm.so, copies each message with malloc: that is the test bus, not the flight path, and is
// not seen by the --wrap=malloc counter, which covers our own objects.)
struct ExecutiveLoop {
  fsw::io::LcmBus bus;
  fsw::io::LoopbackCanBus can;
  fsw::sim::Cho2013Scenario sc = fsw::test::paper_scenario();
  fsw::sim::PlantState state = fsw::test::initial_plant_state(sc);
  std::unique_ptr<fsw::executive::Executive> exec;
  std::unique_ptr<fsw::io::LcmOutbox<formation_sensor_t>> sensors;
  std::int64_t k = 0;
  // Set before start(): the executive's CAN bus instead of the loopback one, and the node that
  // takes its frames after each tick (outside the counted region), assembling the sets.
  fsw::io::CanTransport* can_tx = nullptr;
  fsw::io::CanTransport* can_rx = nullptr;
  fsw::io::ThrusterCommandAssembler assembler;
  std::uint32_t sets = 0;

  fsw::executive::ExecutiveConfig config() const {
    fsw::executive::ExecutiveConfig cfg;
    cfg.gnc = fsw::test::gnc_config(sc);
    return cfg;
  }
  bool start(const fsw::executive::ExecutiveConfig& cfg) {
    if (!bus.open("memq://")) return false;
    exec = std::make_unique<fsw::executive::Executive>(&bus, &bus, can_tx != nullptr ? can_tx : &can.endpoint(0), cfg);
    sensors = std::make_unique<fsw::io::LcmOutbox<formation_sensor_t>>(&bus, "SIL_SENSOR", &formation_sensor_t_encode);
    return exec->init();
  }
  // Heap events during n ticks.
  long cycles(int n) {
    long allocs = 0;
    for (int i = 0; i < n; ++i, ++k) {
      (void)sensors->publish(fsw::test::sensor_from(state, k, 0.1));
      const long a0 = heap_events();
      Eigen::internal::set_is_malloc_allowed(false);
      exec->tick_once(50000000);
      Eigen::internal::set_is_malloc_allowed(true);
      allocs += heap_events() - a0;
      fsw::io::CanFrame f{};
      fsw::io::CanTransport& rx = can_rx != nullptr ? *can_rx : can.endpoint(1);
      while (rx.receive(&f, 0) == fsw::io::RxStatus::kFrame) {
        sets += assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete ? 1u : 0u;
      }
    }
    return allocs;
  }
};

TEST(NoAllocation, ExecutiveTickOverNAnd2NCycles) {
  constexpr int kN = 300;
  ExecutiveLoop loop;
  ASSERT_TRUE(loop.start(loop.config()));
  (void)loop.cycles(2);  // warm-up
  EXPECT_EQ(loop.cycles(kN), 0);
  EXPECT_EQ(loop.cycles(2 * kN), 0);
  EXPECT_EQ(loop.exec->gnc().counters().sensor_accepted, static_cast<std::uint32_t>(3 * kN + 2));
  EXPECT_EQ(loop.exec->gnc().counters().gnc_failures, 0u);
}

// The same tick with the commands on the CAN bus carried over LCM, as the SIL runs it: each set
// packed into one burst and published allocates nothing, and a node on the bus gets every set
// whole, one LCM message per tick (plus one per heartbeat).
TEST(NoAllocation, ExecutiveTickSendingLcmCanBurstsOverNAnd2NCycles) {
  constexpr int kN = 300;
  ExecutiveLoop loop;
  fsw::io::LcmCanTransport tx(&loop.bus, "CAN0", 1);
  fsw::io::LcmCanTransport rx(&loop.bus, "CAN0", 2);
  loop.can_tx = &tx;
  loop.can_rx = &rx;
  ASSERT_TRUE(loop.start(loop.config()));
  ASSERT_TRUE(tx.start(false));
  ASSERT_TRUE(rx.start(true));
  (void)loop.cycles(2);  // warm-up
  EXPECT_EQ(loop.cycles(kN), 0);
  EXPECT_EQ(loop.cycles(2 * kN), 0);
  constexpr auto kTicks = static_cast<std::uint32_t>(3 * kN + 2);
  EXPECT_EQ(loop.exec->gnc().counters().sensor_accepted, kTicks);
  EXPECT_EQ(loop.sets, kTicks);
  const std::uint32_t heartbeats = (kTicks + 9) / 10;  // housekeeping on ticks 0, 10, 20, ...
  EXPECT_EQ(tx.counters().tx_bursts, kTicks + heartbeats);
  EXPECT_EQ(tx.counters().tx_ok, kTicks * 6 + heartbeats);
  EXPECT_EQ(rx.counters().rx_ok, kTicks * 6 + heartbeats);
  EXPECT_EQ(loop.exec->counters().can_tx_errors, 0u);
}

TEST(NoAllocation, ExecutiveTickWithPdAddonOverNAnd2NCycles) {
  // In KEEP with the PD add-on of Eq. (89) (reference propagation by RK4).
  constexpr int kN = 300;
  ExecutiveLoop loop;
  auto cfg = loop.config();
  cfg.gnc.pd.enabled = true;
  ASSERT_TRUE(loop.start(cfg));
  (void)loop.cycles(2);  // warm-up
  EXPECT_EQ(loop.cycles(kN), 0);
  EXPECT_EQ(loop.cycles(2 * kN), 0);
  EXPECT_EQ(loop.exec->gnc().counters().sensor_accepted, static_cast<std::uint32_t>(3 * kN + 2));
  EXPECT_EQ(loop.exec->gnc().counters().gnc_failures, 0u);
  EXPECT_EQ(loop.exec->gnc().counters().pd_resets, 1u);
  EXPECT_EQ(loop.exec->gnc().modes().mode(), fsw::executive::Mode::kKeep);
}

// The paths without a valid packet: rejected packets (NaN, a forged step jump, a run of jumps
// that re-synchronises), time-based stale detection into SAFE, and the zero-thrust hold sets
// sent every tick in SAFE.
TEST(NoAllocation, ExecutiveTickWithRejectedPacketsStaleSafeAndZeroHolds) {
  ExecutiveLoop loop;
  auto cfg = loop.config();
  cfg.base_period_ns = 2000000;  // 2 ms
  cfg.gnc.stale_limit = 3;
  ASSERT_TRUE(loop.start(cfg));
  (void)loop.cycles(2);  // warm-up
  std::vector<formation_sensor_t> bad;
  bad.reserve(64);
  for (int i = 0; i < 40; ++i) {
    // Ten agreeing jumps (the fifth re-synchronises, the rest follow it), then jumps that never
    // agree with each other, and NaN packets among them.
    const std::int64_t step = i < 10 ? loop.k + 1000000 + i : loop.k + 10000000LL * i;
    auto m = fsw::test::sensor_from(loop.state, step, 0.1);
    if (i >= 10 && i % 4 == 0) m.X[0] = std::numeric_limits<double>::quiet_NaN();
    bad.push_back(m);
  }
  long allocs = 0;
  for (const auto& m : bad) {
    (void)loop.sensors->publish(m);
    const long a0 = heap_events();
    Eigen::internal::set_is_malloc_allowed(false);
    loop.exec->tick_once(cfg.base_period_ns);
    Eigen::internal::set_is_malloc_allowed(true);
    allocs += heap_events() - a0;
    fsw::io::CanFrame f{};
    while (loop.can.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
    }
  }
  EXPECT_EQ(allocs, 0);
  const auto& c = loop.exec->gnc().counters();
  EXPECT_GT(c.sensor_rejected[static_cast<std::size_t>(fsw::io::SensorCheck::kStepJump)], 0u);
  EXPECT_GT(c.sensor_rejected[static_cast<std::size_t>(fsw::io::SensorCheck::kNotFinite)], 0u);
  EXPECT_GE(c.sensor_resyncs, 1u);
  EXPECT_GT(c.zero_holds, 0u);
  EXPECT_EQ(loop.exec->gnc().modes().mode(), fsw::executive::Mode::kSafe);
}

TEST(NoAllocation, ExecutiveTickWithTheDdsGroundPort) {
  // The executive's calls into the DDS ground port -- telecommand servicing, a telemetry sample
  // every cycle, mode events -- on a bridge whose queues are not drained (not started): the
  // control-thread side only, including the telemetry-queue overflow after its depth.
  constexpr int kDepth = static_cast<int>(fsw::io::dds::DdsBridge::kTelemetryDepth);
  constexpr int kN = kDepth / 2;
  fsw::io::dds::DdsBridge bridge(fsw::io::dds::BridgeConfig{});
  fsw::io::dds::DdsGroundPort port(&bridge);
  ExecutiveLoop loop;
  auto cfg = loop.config();
  cfg.ground = &port;
  cfg.ground_telemetry_every = 1;
  ASSERT_TRUE(loop.start(cfg));
  (void)loop.cycles(1);  // the first tick is still initialisation
  EXPECT_EQ(loop.cycles(kN), 0);
  EXPECT_EQ(loop.cycles(2 * kN), 0);
  EXPECT_EQ(bridge.counters().telemetry_dropped, static_cast<std::uint64_t>(3 * kN + 1 - kDepth));
}

namespace {
// In memory: hands out one telecommand every `every` polls (rho0, gains, target in turn) and
// counts what the executive publishes; fixed-size, no heap.
class MemoryGroundPort final : public fsw::interfaces::GroundPort {
 public:
  int every = 10;
  int polls = 0;
  std::uint64_t next_id = 1;
  std::uint64_t telemetry = 0, events = 0, acks = 0;
  bool publish_telemetry(const fsw::interfaces::TelemetrySample&) noexcept override { return ++telemetry, true; }
  bool publish_event(const fsw::interfaces::GroundEvent&) noexcept override { return ++events, true; }
  bool acknowledge(const fsw::interfaces::Telecommand&, const fsw::interfaces::CommandOutcome&) noexcept override {
    return ++acks, true;
  }
  bool poll_telecommand(fsw::interfaces::Telecommand* out) noexcept override {
    if (++polls % every != 0) return false;
    using K = fsw::interfaces::CommandKind;
    constexpr K kinds[] = {K::kSetRho0, K::kSetGains, K::kSetTarget};
    *out = fsw::interfaces::Telecommand{};
    out->cmd_id = next_id++;
    out->kind = kinds[out->cmd_id % 3];
    const double w = static_cast<double>(out->cmd_id % 2);
    out->args = {1990.0 + 10.0 * w, 0.0, 0.0, 0.0, 0.0, 0.0};
    if (out->kind == K::kSetGains) out->args = {0.003 + 1e-4 * w, 0.003, 0.0, 0.0, 0.0, 0.0};
    if (out->kind == K::kSetTarget) out->args = {0.0, 0.0, 10.0 * w, 0.0, 0.0, 0.0};
    return true;
  }
};
}  // namespace

TEST(NoAllocation, ExecutiveTickServicingTelecommandsThroughAnInMemoryPort) {
  // The whole cycle with the ground port in use: a telecommand (rho0, gains or target) serviced
  // every few ticks -- validated, applied, acknowledged, its parameter-change event raised --
  // and a telemetry sample every cycle.
  constexpr int kN = 200;
  MemoryGroundPort port;
  ExecutiveLoop loop;
  auto cfg = loop.config();
  cfg.ground = &port;
  cfg.ground_telemetry_every = 1;
  ASSERT_TRUE(loop.start(cfg));
  (void)loop.cycles(1);  // the first tick is still initialisation
  EXPECT_EQ(loop.cycles(kN), 0);
  EXPECT_EQ(loop.cycles(2 * kN), 0);
  EXPECT_GT(loop.exec->counters().commands_accepted, static_cast<std::uint32_t>(kN / 10));
  EXPECT_EQ(loop.exec->counters().commands_rejected, 0u);
  EXPECT_EQ(port.acks, 2u * loop.exec->counters().commands_accepted);
  // One event per parameter change, plus the mode events (BOOT -> STANDBY -> KEEP at init).
  EXPECT_EQ(port.events, static_cast<std::uint64_t>(loop.exec->counters().commands_accepted +
                                                    loop.exec->gnc().modes().transitions()));
  EXPECT_EQ(port.telemetry, static_cast<std::uint64_t>(3 * kN + 1));
  EXPECT_EQ(loop.exec->gnc().counters().gnc_failures, 0u);
}

// RECONFIG (Yoshimura 2018, case 1): closed loop against the reconfiguration plant. Only the
// flight side is counted (offer_sensor, step, CAN send/receive, command assembly); building the
// packet and advancing the plant are the plant's work. The first counted cycles include the
// start-up torque clamp (the first 5.7 s), the rest the tracker in steady state.
struct ReconfigLoop {
  static constexpr double kDt = 0.1;
  fsw::sim::ReconfigPlant plant = fsw::test::reconfig_plant_at_t0(kDt);
  fsw::executive::GncCycle gnc;
  fsw::executive::CycleOutput out;
  fsw::io::LoopbackCanBus bus;
  fsw::io::ThrusterCommandAssembler assembler;
  std::int64_t step = fsw::test::reconfig_first_step(kDt);
  std::uint32_t complete = 0;
  bool init_ok = gnc.init(fsw::test::reconfig_gnc_config());

  long run(int cycles) {
    long allocs = 0;
    for (int i = 0; i < cycles; ++i, ++step) {
      const formation_sensor_t m = fsw::test::sensor_from(plant.eci_state(), step, kDt);
      const long a0 = heap_events();
      Eigen::internal::set_is_malloc_allowed(false);
      (void)gnc.offer_sensor(m, step * gnc.config().base_period_ns);
      gnc.step(static_cast<std::uint64_t>(step), &out);
      for (const auto& f : out.frames) (void)bus.endpoint(0).send(f);
      fsw::io::CanFrame f{};
      bool got = false;
      while (bus.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
        if (assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete) {
          ++complete;
          got = true;
        }
      }
      Eigen::internal::set_is_malloc_allowed(true);
      allocs += heap_events() - a0;
      if (got) (void)plant.advance(kDt, assembler.command().thrust_n);
    }
    return allocs;
  }
};

TEST(NoAllocation, ReconfigGncCycleOverNAnd2NCycles) {
  constexpr int kN = 500;
  ReconfigLoop loop;
  ASSERT_TRUE(loop.init_ok);
  ASSERT_EQ(loop.gnc.modes().mode(), fsw::executive::Mode::kReconfig);
  (void)loop.run(1);  // first cycle after init
  EXPECT_EQ(loop.run(kN), 0) << "allocations in " << kN << " RECONFIG cycles";
  EXPECT_EQ(loop.run(2 * kN), 0) << "allocations in " << 2 * kN << " RECONFIG cycles";
  EXPECT_EQ(loop.complete, static_cast<std::uint32_t>(3 * kN + 1));
  EXPECT_EQ(loop.gnc.counters().gnc_failures, 0u);
  EXPECT_EQ(loop.gnc.counters().reconfig_steps, static_cast<std::uint32_t>(3 * kN + 1));
  EXPECT_GT(loop.gnc.counters().reconfig_torque_limited, 0u);
  EXPECT_EQ(loop.gnc.modes().mode(), fsw::executive::Mode::kReconfig);
}

TEST(NoAllocation, ReconfigExecutiveTickOverNAnd2NCycles) {
  // As ExecutiveTickOverNAnd2NCycles, in RECONFIG, the plant advanced with the decoded command.
  constexpr int kN = 300;
  constexpr double kDt = 0.1;
  fsw::io::LcmBus bus;
  ASSERT_TRUE(bus.open("memq://"));
  fsw::io::LoopbackCanBus can;
  fsw::executive::ExecutiveConfig cfg;
  cfg.gnc = fsw::test::reconfig_gnc_config();
  fsw::executive::Executive exec(&bus, &bus, &can.endpoint(0), cfg);
  ASSERT_TRUE(exec.init());
  ASSERT_EQ(exec.gnc().modes().mode(), fsw::executive::Mode::kReconfig);
  fsw::io::LcmOutbox<formation_sensor_t> out(&bus, "SIL_SENSOR", &formation_sensor_t_encode);
  fsw::sim::ReconfigPlant plant = fsw::test::reconfig_plant_at_t0(kDt);
  std::int64_t k = fsw::test::reconfig_first_step(kDt);
  fsw::io::ThrusterCommandAssembler assembler;
  auto cycles = [&](int n) {
    long allocs = 0;
    for (int i = 0; i < n; ++i, ++k) {
      (void)out.publish(fsw::test::sensor_from(plant.eci_state(), k, kDt));
      const long a0 = heap_events();
      Eigen::internal::set_is_malloc_allowed(false);
      exec.tick_once(50000000);
      Eigen::internal::set_is_malloc_allowed(true);
      allocs += heap_events() - a0;
      fsw::io::CanFrame f{};
      bool got = false;
      while (can.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
        got = assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete || got;
      }
      if (got) (void)plant.advance(kDt, assembler.command().thrust_n);
    }
    return allocs;
  };
  (void)cycles(2);  // warm-up
  EXPECT_EQ(cycles(kN), 0);
  EXPECT_EQ(cycles(2 * kN), 0);
  EXPECT_EQ(exec.gnc().counters().sensor_accepted, static_cast<std::uint32_t>(3 * kN + 2));
  EXPECT_EQ(exec.gnc().counters().gnc_failures, 0u);
  EXPECT_EQ(exec.gnc().counters().reconfig_steps, static_cast<std::uint32_t>(3 * kN + 2));
}

}  // namespace
