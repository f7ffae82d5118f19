#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "executive/allocation.hpp"
#include "executive/modes.hpp"
#include "executive/rate_groups.hpp"
#include "io/loopback_can.hpp"
#include "sil_fixture.hpp"

namespace {

using fsw::executive::AllocationStatus;
using fsw::executive::Mode;
using fsw::executive::ModeManager;
using fsw::executive::ModeReason;
using fsw::gnc::Vec3;

std::array<double, 3> to_arr(const Vec3& v) { return {v(0), v(1), v(2)}; }

TEST(Allocation, ExactAndNonNegativeForRandomWrenches) {
  unsigned s = 7;
  auto rnd = [&s]() {
    s = s * 1664525u + 1013904223u;
    return (static_cast<double>(s >> 8) / 16777216.0) * 2.0 - 1.0;
  };
  for (int n = 0; n < 1000; ++n) {
    const Vec3 f(1e-3 * rnd(), 1e-3 * rnd(), 1e-3 * rnd());
    const Vec3 tau(1e-4 * rnd(), 1e-4 * rnd(), 1e-4 * rnd());
    const auto a = fsw::executive::allocate(f, tau, 0.01);
    ASSERT_EQ(a.status, AllocationStatus::kOk);
    for (double t : a.thrust) {
      ASSERT_GE(t, 0.0);
      ASSERT_LE(t, 0.01);
    }
    const auto w = fsw::interfaces::thruster_wrench(a.thrust);
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_NEAR(w.force[i], to_arr(f)[i], 1e-17);
      ASSERT_NEAR(w.torque[i], to_arr(tau)[i], 1e-17);
    }
  }
}

TEST(Allocation, SaturationScalesUniformlyAndIsReported) {
  const Vec3 f(0.05, -0.01, 0.0);
  const Vec3 tau(0.0, 0.0, 1e-3);
  const auto a = fsw::executive::allocate(f, tau, 0.01);
  EXPECT_EQ(a.status, AllocationStatus::kSaturated);
  double peak = 0.0;
  for (double t : a.thrust) peak = std::max(peak, t);
  EXPECT_NEAR(peak, 0.01, 1e-15);
  const auto w = fsw::interfaces::thruster_wrench(a.thrust);
  EXPECT_NEAR(w.force[0] / f(0), a.scale, 1e-12);
  EXPECT_NEAR(w.force[1] / f(1), a.scale, 1e-12);
  EXPECT_NEAR(w.torque[2] / tau(2), a.scale, 1e-12);
}

TEST(Allocation, InvalidInputMeansAllOff) {
  const auto a = fsw::executive::allocate(Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0), Vec3::Zero(), 0.01);
  EXPECT_EQ(a.status, AllocationStatus::kInvalidInput);
  for (double t : a.thrust) EXPECT_EQ(t, 0.0);
  EXPECT_EQ(fsw::executive::allocate(Vec3::Zero(), Vec3::Zero(), -1.0).status, AllocationStatus::kInvalidInput);
}

TEST(Modes, TransitionTableAndEvents) {
  ModeManager m;
  EXPECT_EQ(m.mode(), Mode::kBoot);
  EXPECT_FALSE(m.request(Mode::kKeep, ModeReason::kCommand, 1));  // BOOT -> KEEP not allowed
  EXPECT_TRUE(m.request(Mode::kStandby, ModeReason::kInit, 2));
  EXPECT_TRUE(m.request(Mode::kKeep, ModeReason::kCommand, 3));
  EXPECT_FALSE(m.request(Mode::kReconfig, ModeReason::kCommand, 4));  // no reconfiguration plan
  EXPECT_TRUE(m.request(Mode::kSafe, ModeReason::kStaleSensor, 5));
  EXPECT_FALSE(m.request(Mode::kKeep, ModeReason::kCommand, 6));  // SAFE exits only to STANDBY
  EXPECT_TRUE(m.request(Mode::kStandby, ModeReason::kCommand, 7));
  EXPECT_EQ(m.transitions(), 4u);
  EXPECT_EQ(m.refused(), 3u);
  fsw::executive::ModeEvent e{};
  int n = 0;
  while (m.pop_event(&e)) ++n;
  EXPECT_EQ(n, 7);
  EXPECT_EQ(e.to, Mode::kStandby);
  EXPECT_EQ(e.cycle, 7u);
}

TEST(Modes, ReconfigNeedsAPlanAndIsEnteredFromStandbyOrKeep) {
  ModeManager m;
  ASSERT_TRUE(m.request(Mode::kStandby, ModeReason::kInit, 0));
  EXPECT_FALSE(m.request(Mode::kReconfig, ModeReason::kCommand, 1));  // no plan configured
  EXPECT_EQ(m.mode(), Mode::kStandby);
  m.set_reconfig_available(true);
  EXPECT_TRUE(m.request(Mode::kReconfig, ModeReason::kCommand, 2));
  EXPECT_FALSE(m.request(Mode::kKeep, ModeReason::kCommand, 3));  // RECONFIG -> KEEP not allowed
  EXPECT_TRUE(m.request(Mode::kStandby, ModeReason::kComplete, 4));
  EXPECT_TRUE(m.request(Mode::kReconfig, ModeReason::kCommand, 5));
  EXPECT_TRUE(m.request(Mode::kSafe, ModeReason::kStaleSensor, 6));
  EXPECT_FALSE(m.request(Mode::kReconfig, ModeReason::kCommand, 7));  // SAFE exits only to STANDBY
  EXPECT_EQ(m.refused(), 3u);
  EXPECT_TRUE(ModeManager::allowed(Mode::kKeep, Mode::kReconfig));
  EXPECT_FALSE(ModeManager::allowed(Mode::kBoot, Mode::kReconfig));
  fsw::executive::ModeEvent e{};
  int n = 0;
  bool complete_logged = false;
  while (m.pop_event(&e)) {
    ++n;
    complete_logged = complete_logged || (e.from == Mode::kReconfig && e.reason == ModeReason::kComplete);
  }
  EXPECT_EQ(n, 8);  // 5 transitions + 3 refusals
  EXPECT_TRUE(complete_logged);
  EXPECT_STREQ(fsw::executive::to_string(ModeReason::kComplete), "manoeuvre complete");
}

TEST(Modes, EventLogIsBoundedAndCountsLosses) {
  ModeManager m;
  (void)m.request(Mode::kStandby, ModeReason::kInit, 0);
  for (int i = 0; i < 100; ++i) {
    (void)m.request(i % 2 == 0 ? Mode::kKeep : Mode::kStandby, ModeReason::kCommand, static_cast<std::uint64_t>(i));
  }
  EXPECT_EQ(m.events_lost(), 101u - ModeManager::kEventLogDepth);
}

void count_task(void* ctx, std::uint64_t) { ++*static_cast<int*>(ctx); }

TEST(RateGroups, DividersAndOffsets) {
  fsw::executive::RateGroupScheduler s(100000000);
  int fast = 0, slow = 0;
  ASSERT_TRUE(s.add({"fast", 1, 0, 0, &count_task, &fast}));
  ASSERT_TRUE(s.add({"slow", 10, 3, 0, &count_task, &slow}));
  EXPECT_FALSE(s.add({"bad", 0, 0, 0, &count_task, &slow}));
  EXPECT_FALSE(s.add({"bad", 4, 4, 0, &count_task, &slow}));
  for (std::uint64_t t = 0; t < 100; ++t) s.run_tick(t);
  EXPECT_EQ(fast, 100);
  EXPECT_EQ(slow, 10);
  EXPECT_EQ(s.stats(1).runs, 10u);
}

void slow_task(void*, std::uint64_t) {
  const std::int64_t until = fsw::executive::monotonic_ns() + 2000000;
  while (fsw::executive::monotonic_ns() < until) {
  }
}

TEST(RateGroups, OverrunsAndSlipsAreCounted) {
  fsw::executive::RateGroupScheduler s(1000000);  // 1 ms base period
  ASSERT_TRUE(s.add({"slow", 1, 0, 500000, &slow_task, nullptr}));
  for (std::uint64_t t = 0; t < 3; ++t) s.run_tick(t);
  EXPECT_EQ(s.stats(0).overruns, 3u);
  EXPECT_EQ(s.slips(), 3u);
  EXPECT_GE(s.stats(0).max_ns, 2000000);
}

// A tick that starts more than one base period after its due time is a slip, even when its
// groups run quickly: the measurement is the tick's start by the clock (a stopped or starved
// process), not only its execution time.
std::int64_t g_fake_now_ns = 0;
std::int64_t fake_clock() { return g_fake_now_ns; }

TEST(RateGroups, ATickStartingLateByTheClockIsASlip) {
  constexpr std::int64_t kPeriod = 100000000;
  fsw::executive::RateGroupScheduler s(kPeriod, &fake_clock);
  int n = 0;
  ASSERT_TRUE(s.add({"fast", 1, 0, 0, &count_task, &n}));
  g_fake_now_ns = 1000;
  s.run_tick(0);
  g_fake_now_ns += kPeriod;  // on time
  s.run_tick(1);
  g_fake_now_ns += 2 * kPeriod;  // due + one period: still not late
  s.run_tick(2);
  EXPECT_EQ(s.slips(), 0u);
  g_fake_now_ns += 4 * kPeriod;  // a 3-period stall
  s.run_tick(3);
  EXPECT_EQ(s.slips(), 1u);
  EXPECT_EQ(s.late_ticks(), 1u);
  g_fake_now_ns += kPeriod;
  s.run_tick(4);
  EXPECT_EQ(s.slips(), 1u);
  EXPECT_EQ(n, 5);
}

class GncCycleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    sc_ = fsw::test::paper_scenario();
    state_ = fsw::test::initial_plant_state(sc_);
    gnc_.init(fsw::test::gnc_config(sc_));
  }
  // A packet offered at the start of base tick `tick` (the clock of step(tick, out)).
  fsw::io::SensorCheck offer(const formation_sensor_t& m, std::uint64_t tick = 0) {
    return gnc_.offer_sensor(m, static_cast<std::int64_t>(tick) * gnc_.config().base_period_ns);
  }
  fsw::sim::Cho2013Scenario sc_;
  fsw::sim::PlantState state_;
  fsw::executive::GncCycle gnc_;
  fsw::executive::CycleOutput out_;
};

TEST_F(GncCycleTest, KeepProducesAValidCommandSet) {
  ASSERT_EQ(gnc_.modes().mode(), Mode::kKeep);
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 0, 0.1)), fsw::io::SensorCheck::kOk);
  gnc_.step(0, &out_);
  ASSERT_TRUE(out_.command_ready);
  EXPECT_EQ(out_.law.status, fsw::gnc::Status::kOk);
  double sum = 0.0;
  for (double t : out_.command.thrust_n) sum += t;
  EXPECT_GT(sum, 0.0);
  fsw::io::ThrusterCommandAssembler a;
  fsw::io::ThrusterCommandAssembler::Result r{};
  for (const auto& f : out_.frames) r = a.accept(f);
  EXPECT_EQ(r, fsw::io::ThrusterCommandAssembler::Result::kComplete);
  EXPECT_EQ(a.command().mode, Mode::kKeep);
}

TEST_F(GncCycleTest, RejectsAndCountsBadPackets) {
  auto m = fsw::test::sensor_from(state_, 5, 0.1);
  ASSERT_EQ(offer(m), fsw::io::SensorCheck::kOk);
  EXPECT_EQ(offer(m), fsw::io::SensorCheck::kStaleStep);  // time not moving forward
  m.step = 4;
  m.t = 0.4;
  EXPECT_EQ(offer(m), fsw::io::SensorCheck::kStaleStep);  // time going backwards
  m = fsw::test::sensor_from(state_, 6, 0.1);
  m.X[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(offer(m), fsw::io::SensorCheck::kNotFinite);
  m = fsw::test::sensor_from(state_, 6, 0.1);
  m.u[0] += 0.1;
  EXPECT_EQ(offer(m), fsw::io::SensorCheck::kQuaternionNorm);
  EXPECT_EQ(gnc_.counters().sensor_rejected_total(), 4u);
  EXPECT_EQ(gnc_.counters().sensor_accepted, 1u);
}

// The plant is live (its packet accepted this tick): a forged packet inside the window (step +
// 20, t = step * dt, otherwise valid) and a burst of agreeing packets far ahead are refused as
// jumps while live, and neither moves the window the plant's next packets are judged by.
TEST_F(GncCycleTest, ForgedJumpsWhileThePlantIsLiveAreRefusedAndDoNotMoveTheWindow) {
  const std::uint32_t n = gnc_.config().limits.resync_packets;
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 100, 0.1), 100), fsw::io::SensorCheck::kOk);
  gnc_.step(100, &out_);
  EXPECT_EQ(offer(fsw::test::sensor_from(state_, 120, 0.1), 100), fsw::io::SensorCheck::kJumpWhileLive);
  for (std::uint32_t i = 0; i < 2 * n; ++i) {
    EXPECT_EQ(offer(fsw::test::sensor_from(state_, 1000101 + i, 0.1), 100), fsw::io::SensorCheck::kJumpWhileLive);
  }
  EXPECT_EQ(offer(fsw::test::sensor_from(state_, std::numeric_limits<std::int64_t>::max(), 0.1), 100),
            fsw::io::SensorCheck::kJumpWhileLive);
  for (std::int64_t k = 101; k < 130; ++k) {
    const auto tick = static_cast<std::uint64_t>(k);
    ASSERT_EQ(offer(fsw::test::sensor_from(state_, k, 0.1), tick), fsw::io::SensorCheck::kOk) << k;
    gnc_.step(tick, &out_);
    ASSERT_TRUE(out_.command_ready);
    EXPECT_EQ(offer(fsw::test::sensor_from(state_, k + 2, 0.1), tick), fsw::io::SensorCheck::kJumpWhileLive);
  }
  const auto& c = gnc_.counters();
  EXPECT_EQ(c.sensor_rejected[static_cast<std::size_t>(fsw::io::SensorCheck::kJumpWhileLive)], 2 * n + 2 + 29);
  EXPECT_EQ(c.sensor_accepted, 30u);
  EXPECT_EQ(c.sensor_resyncs, 0u);
  EXPECT_EQ(c.stale_ticks, 0u);
  EXPECT_EQ(gnc_.modes().mode(), Mode::kKeep);
}

// A lost datagram: the step after the missing one is taken once the stream has been silent for
// one base period by the fsw's own clock, and not a nanosecond earlier.
TEST_F(GncCycleTest, AStepPastTheNextIsTakenOnlyAfterABasePeriodOfSilence) {
  const std::int64_t p = gnc_.config().base_period_ns;
  ASSERT_EQ(gnc_.offer_sensor(fsw::test::sensor_from(state_, 5, 0.1), 5 * p), fsw::io::SensorCheck::kOk);
  EXPECT_EQ(gnc_.offer_sensor(fsw::test::sensor_from(state_, 7, 0.1), 6 * p - 1), fsw::io::SensorCheck::kJumpWhileLive);
  EXPECT_EQ(gnc_.offer_sensor(fsw::test::sensor_from(state_, 7, 0.1), 6 * p), fsw::io::SensorCheck::kOk);
  const std::int64_t gap = gnc_.config().limits.max_step_gap;
  EXPECT_EQ(gnc_.offer_sensor(fsw::test::sensor_from(state_, 7 + gap, 0.1), 9 * p), fsw::io::SensorCheck::kOk);
  EXPECT_EQ(gnc_.counters().sensor_resyncs, 0u);
}

// A plant that really jumped beyond the window (restarted far ahead, a long outage) is followed
// again once the stream has been silent and resync_packets consecutive packets agree; a forger
// interleaved with the live plant never gets there.
TEST_F(GncCycleTest, AJumpBeyondTheWindowIsFollowedOnlyAfterSilenceAndAgreement) {
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 0, 0.1), 0), fsw::io::SensorCheck::kOk);
  const std::uint32_t n = gnc_.config().limits.resync_packets;
  for (std::uint32_t i = 1; i <= 3 * n; ++i) {
    ASSERT_EQ(offer(fsw::test::sensor_from(state_, i, 0.1), i), fsw::io::SensorCheck::kOk);
    EXPECT_EQ(offer(fsw::test::sensor_from(state_, 100000 + i, 0.1), i), fsw::io::SensorCheck::kJumpWhileLive);
  }
  EXPECT_EQ(gnc_.counters().sensor_resyncs, 0u);
  const std::int64_t k0 = 5000000;
  const std::uint64_t quiet = 3 * n + 2;  // two base periods after the last accepted packet
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    EXPECT_EQ(offer(fsw::test::sensor_from(state_, k0 + i, 0.1), quiet), fsw::io::SensorCheck::kStepJump);
  }
  EXPECT_EQ(offer(fsw::test::sensor_from(state_, k0 + n - 1, 0.1), quiet), fsw::io::SensorCheck::kOk);
  EXPECT_EQ(gnc_.counters().sensor_resyncs, 1u);
  EXPECT_EQ(offer(fsw::test::sensor_from(state_, k0 + n, 0.1), quiet), fsw::io::SensorCheck::kOk);
}

TEST_F(GncCycleTest, StaleDataGoesSafeWithZeroThrust) {
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 0, 0.1)), fsw::io::SensorCheck::kOk);
  gnc_.step(0, &out_);
  const std::uint32_t limit = gnc_.config().stale_limit;
  for (std::uint32_t i = 1; i <= limit; ++i) {
    gnc_.step(i, &out_);
    EXPECT_FALSE(out_.command_ready);
  }
  EXPECT_EQ(gnc_.modes().mode(), Mode::kSafe);
  EXPECT_EQ(gnc_.counters().stale_ticks, limit);
  // Data comes back: SAFE stays SAFE (exit needs a command) and commands zero thrust.
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 10, 0.1), limit + 1), fsw::io::SensorCheck::kOk);
  gnc_.step(limit + 1, &out_);
  ASSERT_TRUE(out_.command_ready);
  EXPECT_EQ(out_.command.mode, Mode::kSafe);
  for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
}

TEST_F(GncCycleTest, NoStaleCountBeforeTheFirstPacket) {
  for (std::uint64_t i = 0; i < 50; ++i) gnc_.step(i, &out_);
  EXPECT_EQ(gnc_.modes().mode(), Mode::kKeep);
  EXPECT_EQ(gnc_.counters().stale_ticks, 0u);
}

TEST_F(GncCycleTest, RepeatedLawFailuresGoSafe) {
  // The packet check accepts a quaternion norm error the law refuses (kNonUnitQuaternion).
  auto cfg = fsw::test::gnc_config(sc_);
  cfg.limits.quaternion_norm_tolerance = 0.1;
  gnc_.init(cfg);
  for (std::int64_t k = 0; k < 3; ++k) {
    auto m = fsw::test::sensor_from(state_, k, 0.1);
    for (int i = 0; i < 4; ++i) m.u[i] *= 1.01;
    ASSERT_EQ(offer(m), fsw::io::SensorCheck::kOk);
    gnc_.step(static_cast<std::uint64_t>(k), &out_);
    ASSERT_TRUE(out_.command_ready);
    EXPECT_NE(out_.law.status, fsw::gnc::Status::kOk);
    for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
  }
  EXPECT_EQ(gnc_.counters().gnc_failures, 3u);
  EXPECT_EQ(gnc_.modes().mode(), Mode::kSafe);
}

TEST_F(GncCycleTest, StandbyCommandsZeroThrust) {
  ASSERT_TRUE(gnc_.modes().request(Mode::kStandby, ModeReason::kCommand, 0));
  ASSERT_EQ(offer(fsw::test::sensor_from(state_, 0, 0.1)), fsw::io::SensorCheck::kOk);
  gnc_.step(0, &out_);
  ASSERT_TRUE(out_.command_ready);
  EXPECT_EQ(out_.command.mode, Mode::kStandby);
  for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
}

// The flight side and the plant agree on which bus slots carry f1 and f2.

// RECONFIG: case 1 of Yoshimura 2018 against the reconfiguration plant, in process.
class ReconfigCycleTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(gnc_.init(fsw::test::reconfig_gnc_config())); }
  fsw::io::SensorCheck offer(const formation_sensor_t& m) {
    return gnc_.offer_sensor(m, step_ * gnc_.config().base_period_ns);
  }
  formation_sensor_t packet(std::int64_t step) const {
    return fsw::test::sensor_from(plant_.eci_state(), step, kDt);
  }
  // One closed-loop step: packet, cycle, frames decoded, plant advanced with the decoded set.
  void cycle() {
    psi_before_ = plant_.state().psi;
    ASSERT_EQ(offer(packet(step_)), fsw::io::SensorCheck::kOk);
    gnc_.step(static_cast<std::uint64_t>(step_), &out_);
    ASSERT_TRUE(out_.command_ready);
    fsw::io::ThrusterCommandAssembler a;
    fsw::io::ThrusterCommandAssembler::Result r{};
    for (const auto& f : out_.frames) r = a.accept(f);
    ASSERT_EQ(r, fsw::io::ThrusterCommandAssembler::Result::kComplete);
    thrust_ = a.command().thrust_n;
    (void)plant_.advance(kDt, thrust_);
    ++step_;
  }
  static constexpr double kDt = 0.1;
  fsw::executive::GncCycle gnc_;
  fsw::executive::CycleOutput out_;
  fsw::sim::ReconfigPlant plant_ = fsw::test::reconfig_plant_at_t0(kDt);
  std::int64_t step_ = fsw::test::reconfig_first_step(kDt);
  std::array<double, fsw::interfaces::kNumThrusters> thrust_{};
  double psi_before_ = 0.0;
};

TEST_F(ReconfigCycleTest, PlanAtInitAndOnlySlotsOfF1F2AreCommanded) {
  EXPECT_EQ(gnc_.modes().mode(), Mode::kReconfig);
  EXPECT_NEAR(gnc_.reconfig_plan().t0, 7036.0, 1e-9);
  EXPECT_NEAR(gnc_.reconfig_plan().cost, 1.3468e-5, 1e-8);  // docs/reconfiguration.md, case 1
  for (int i = 0; i < 200; ++i) cycle();
  EXPECT_EQ(gnc_.counters().gnc_failures, 0u);
  EXPECT_EQ(gnc_.counters().reconfig_steps, 200u);
  EXPECT_EQ(gnc_.counters().reconfig_negative, 0u);
  EXPECT_GT(gnc_.counters().reconfig_torque_limited, 0u);  // start-up clamp (5.7 s for case 1)
  ASSERT_TRUE(out_.reconfig.active);
  EXPECT_EQ(out_.command.mode, Mode::kReconfig);
  for (std::size_t i = 0; i < thrust_.size(); ++i) {
    if (i == fsw::interfaces::kReconfigSlotF1 || i == fsw::interfaces::kReconfigSlotF2) {
      EXPECT_GT(thrust_[i], 0.0);
    } else {
      EXPECT_EQ(thrust_[i], 0.0) << "thruster " << i;
    }
  }
  // The bus carries the law's f1, f2 (1 nN resolution).
  EXPECT_NEAR(thrust_[fsw::interfaces::kReconfigSlotF1], out_.reconfig.law.allocation.f1, 1e-9);
  EXPECT_NEAR(thrust_[fsw::interfaces::kReconfigSlotF2], out_.reconfig.law.allocation.f2, 1e-9);
  // The measured psi (from the ECI quaternion) is the plant's, to rounding.
  EXPECT_NEAR(std::remainder(out_.reconfig.psi - psi_before_, 2.0 * M_PI), 0.0, 1e-12);
  // After the start-up transient the attitude tracks the reference direction.
  EXPECT_NEAR(std::remainder(out_.reconfig.psi - out_.reconfig.law.reference.psi, 2.0 * M_PI), 0.0, 1e-3);
}

TEST_F(ReconfigCycleTest, StaleDataGoesSafeWithZeroThrust) {
  cycle();
  const std::uint32_t limit = gnc_.config().stale_limit;
  for (std::uint32_t i = 1; i <= limit; ++i) {
    gnc_.step(static_cast<std::uint64_t>(step_) + i, &out_);
    EXPECT_FALSE(out_.command_ready);
  }
  EXPECT_EQ(gnc_.modes().mode(), Mode::kSafe);
  step_ += limit;
  ASSERT_EQ(offer(packet(step_)), fsw::io::SensorCheck::kOk);
  gnc_.step(static_cast<std::uint64_t>(step_), &out_);
  ASSERT_TRUE(out_.command_ready);
  EXPECT_EQ(out_.command.mode, Mode::kSafe);
  for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
}

TEST_F(ReconfigCycleTest, StandbyOnCommandAndBackIntoReconfig) {
  cycle();
  ASSERT_TRUE(gnc_.modes().request(Mode::kStandby, ModeReason::kCommand, 1));
  cycle();
  EXPECT_EQ(out_.command.mode, Mode::kStandby);
  for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
  ASSERT_TRUE(gnc_.modes().request(Mode::kReconfig, ModeReason::kCommand, 2));
  cycle();
  EXPECT_EQ(out_.command.mode, Mode::kReconfig);
  EXPECT_GT(out_.command.thrust_n[fsw::interfaces::kReconfigSlotF1] + out_.command.thrust_n[fsw::interfaces::kReconfigSlotF2], 0.0);
}

TEST_F(ReconfigCycleTest, NonPlanarAttitudeIsALawFailureAndRepeatedGoesSafe) {
  for (int k = 0; k < 3; ++k) {
    auto m = packet(step_);
    // Body tilted 5 deg about x: body z no longer along the orbit normal.
    const double c = std::cos(0.5 * 5.0 * M_PI / 180.0), s = std::sin(0.5 * 5.0 * M_PI / 180.0);
    const fsw::gnc::Vec4 u(m.u[0], m.u[1], m.u[2], m.u[3]);
    const fsw::gnc::Vec4 q(c * u(0) - s * u(1), c * u(1) + s * u(0), c * u(2) + s * u(3), c * u(3) - s * u(2));
    for (int i = 0; i < 4; ++i) m.u[i] = q(i);
    ASSERT_EQ(offer(m), fsw::io::SensorCheck::kOk);
    gnc_.step(static_cast<std::uint64_t>(step_), &out_);
    ++step_;
    ASSERT_TRUE(out_.command_ready);
    EXPECT_FALSE(out_.reconfig.active);
    for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
  }
  EXPECT_EQ(gnc_.counters().gnc_failures, 3u);
  EXPECT_EQ(gnc_.modes().mode(), Mode::kSafe);
}

TEST_F(ReconfigCycleTest, EndTimeReachedGoesStandby) {
  step_ = static_cast<std::int64_t>(std::llround(gnc_.reconfig_plan().tf / kDt));
  ASSERT_EQ(offer(packet(step_)), fsw::io::SensorCheck::kOk);
  gnc_.step(static_cast<std::uint64_t>(step_), &out_);
  ASSERT_TRUE(out_.command_ready);
  EXPECT_EQ(gnc_.modes().mode(), Mode::kStandby);
  for (double t : out_.command.thrust_n) EXPECT_EQ(t, 0.0);
}

TEST(ReconfigInit, ImpossiblePlanFailsInitAndRefusesReconfig) {
  auto cfg = fsw::test::reconfig_gnc_config();
  cfg.reconfig.tf = cfg.reconfig.t0;  // empty manoeuvre
  fsw::executive::GncCycle g;
  EXPECT_FALSE(g.init(cfg));
  EXPECT_EQ(g.modes().mode(), Mode::kStandby);
  EXPECT_FALSE(g.modes().reconfig_available());
}

// The reconfiguration plant's ECI view (what the sensor packets carry) against its leader-frame
// state: circular leader orbit, relative position/velocity by the transport theorem, body x at
// the inertial angle theta + psi, body rate omega_z = psi_dot + Omega.
TEST(ReconfigPlant, EciStateIsTheLeaderFrameState) {
  fsw::sim::ReconfigPlant p = fsw::test::reconfig_plant_at_t0(0.1);
  std::array<double, fsw::interfaces::kNumThrusters> thr{};
  thr[fsw::interfaces::kReconfigSlotF1] = 0.004;
  thr[fsw::interfaces::kReconfigSlotF2] = 0.003;
  for (int i = 0; i < 50; ++i) (void)p.advance(0.1, thr);
  const auto& c = p.config();
  const auto e = p.eci_state();
  const double w = c.omega;
  EXPECT_NEAR(e.leader_r.norm(), c.leader_radius(), 1e-6);
  EXPECT_NEAR(e.leader_v.norm(), c.leader_radius() * w, 1e-9);
  EXPECT_NEAR(w * w * std::pow(c.leader_radius(), 3), c.mu, 1e-6 * c.mu);  // circular, Eqs. 1-2
  const Vec3 xh = e.leader_r.normalized();
  const Vec3 zh = e.leader_r.cross(e.leader_v).normalized();
  const Vec3 yh = zh.cross(xh);
  const Vec3 rho = e.X - e.leader_r;
  const Vec3 rho_dot = e.Xd - e.leader_v - w * zh.cross(rho);
  const auto& s = p.state();
  EXPECT_NEAR(rho.dot(xh), s.rel(0), 1e-6);
  EXPECT_NEAR(rho.dot(yh), s.rel(1), 1e-6);
  EXPECT_NEAR(rho_dot.dot(xh), s.rel(2), 1e-9);
  EXPECT_NEAR(rho_dot.dot(yh), s.rel(3), 1e-9);
  const fsw::gnc::Mat3 T = fsw::gnc::quat_T(e.u);
  const Vec3 bx = T.row(0).transpose();
  EXPECT_NEAR(std::remainder(std::atan2(bx.dot(yh), bx.dot(xh)) - s.psi, 2.0 * M_PI), 0.0, 1e-12);
  const fsw::gnc::Vec4 ud = 0.5 * fsw::gnc::quat_E1(e.u).transpose() * e.w;
  EXPECT_NEAR(fsw::gnc::body_rate(e.u, ud)(2), s.psi_dot + w, 1e-15);
  // Torque beta1 f1 + beta2 f2 = 0.5 mN m over 5 s from the inertially fixed start.
  EXPECT_NEAR(s.psi_dot + w, (0.5 * 0.004 - 0.5 * 0.003) / c.jz * 5.0, 1e-12);
}

TEST(ReconfigPlant, ThrustIsClippedAndOtherThrustersReported) {
  fsw::sim::ReconfigPlant p = fsw::test::reconfig_plant_at_t0(0.1);
  std::array<double, fsw::interfaces::kNumThrusters> thr{};
  thr[fsw::interfaces::kReconfigSlotF1] = -0.001;
  thr[fsw::interfaces::kReconfigSlotF2] = 1.0;
  thr[5] = 0.002;
  double other = 0.0;
  const auto use = p.advance(0.1, thr, &other);
  EXPECT_EQ(use.f1, 0.0);
  EXPECT_EQ(use.f2, p.config().max_thrust);
  EXPECT_TRUE(use.limited);
  EXPECT_EQ(other, 0.002);
}

// A stuck thruster of the two-thruster vehicle ([[faults]], sim/app/fault_injector.hpp): f1 stuck
// off and f2 stuck on at 0.3 of max thrust deliver 0 and 0.3 max whatever is commanded, while
// the commanded (clipped) thrusts are still reported for the fault's accounting; the torque is
// the forced pair's, beta2 x 0.3 max (Eqs. 30-31), so psi_dot moves by exactly that over the step.
TEST(ReconfigPlant, StuckThrustersDeliverTheirForcedThrustAndTheTorqueFollows) {
  fsw::sim::ReconfigPlant p = fsw::test::reconfig_plant_at_t0(0.1);
  const fsw::sim::ReconfigPlantConfig& c = p.config();
  std::array<double, fsw::interfaces::kNumThrusters> thr{};
  thr[fsw::interfaces::kReconfigSlotF1] = 0.004;
  thr[fsw::interfaces::kReconfigSlotF2] = 2.0 * c.max_thrust;  // clipped to max_thrust as commanded
  fsw::sim::ThrusterOverrides stuck{};
  stuck.forced[fsw::interfaces::kReconfigSlotF1] = true;  // off: thrust 0
  stuck.forced[fsw::interfaces::kReconfigSlotF2] = true;
  stuck.thrust[fsw::interfaces::kReconfigSlotF2] = 0.3 * c.max_thrust;
  const double psi_dot0 = p.state().psi_dot;
  const auto use = p.advance(5.0, thr, nullptr, stuck);
  EXPECT_EQ(use.f1, 0.0);
  EXPECT_EQ(use.f2, 0.3 * c.max_thrust);
  EXPECT_EQ(use.f1_commanded, 0.004);
  EXPECT_EQ(use.f2_commanded, c.max_thrust);
  EXPECT_DOUBLE_EQ(use.impulse, 0.3 * c.max_thrust * 5.0);
  EXPECT_NEAR(p.state().psi_dot - psi_dot0, c.beta2 * 0.3 * c.max_thrust / c.jz * 5.0, 1e-15);
}

}  // namespace
