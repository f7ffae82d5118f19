// The stuck thrusters of [[faults]] (sim/app/fault_injector.hpp) in the plant, open loop: a
// follower in free space (no gravity) with an inertia so large that the fault's torque cannot
// turn it (omega' ~ 1e-15 rad/s^2), flown on a known command profile with and without the fault.
// The truths are computed here from the commands alone:
//   (the velocities to 1e-14 m/s: the rounding of ~1e-3 m/s sums over 240 RK4 sub-steps)
//   stuck off: the slot delivers exactly 0 over the window, the fault removed
//     J = sum over the window's steps of command x dt, and the final velocities differ by
//     J / m along the slot's force direction (RK4 is exact for a constant force in free space);
//   stuck on: the slot delivers level x max_thrust x (window length) -- to within one step's
//     level x max_thrust x dt, the window being rounded to whole steps -- and its scale error
//     does not apply.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "app/fault_injector.hpp"
#include "plant/plant.hpp"

namespace {

namespace cfg = fsw::config;
using fsw::gnc::Vec3;
using fsw::sim::ThrusterArray;

constexpr double kDt = 0.1;
constexpr int kSteps = 60;
constexpr double kMaxThrust = 0.01;
constexpr double kMass = 6.5;

fsw::sim::PlantConfig free_space() {
  fsw::sim::PlantConfig c;
  c.earth.gm = 0.0;
  c.earth.j2 = 0.0;
  c.mass = kMass;
  c.inertia = Vec3(1e12, 1e12, 1e12);
  c.max_thrust = kMaxThrust;
  c.substeps = 4;
  return c;
}

fsw::sim::PlantState start() {
  fsw::sim::PlantState s;
  s.leader_r = Vec3(7.0e6, 0.0, 0.0);
  s.leader_v = Vec3(0.0, 7.5e3, 0.0);
  s.X = s.leader_r + Vec3(100.0, 0.0, 0.0);
  s.Xd = Vec3::Zero();  // at rest: the velocity differences are not lost in the rounding of 7.5 km/s
  return s;
}

// Command of step k: every thruster between 0.2 and 0.9 of max thrust, varying with k.
ThrusterArray command(int k) {
  ThrusterArray t{};
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = kMaxThrust * (0.55 + 0.35 * std::sin(0.3 * k + static_cast<double>(i)));
  return t;
}

struct Flight {
  fsw::sim::PlantState end;
  nlohmann::json faults;
};

Flight fly(const fsw::sim::PlantConfig& c, const std::vector<cfg::FaultEntry>& faults) {
  fsw::sim::Plant p(c, start());
  fsw::sim::FollowerFaults f(1, faults, kMaxThrust);
  for (int k = 0; k < kSteps; ++k) {
    f.begin_step(k * kDt, nullptr);
    f.account(p.advance(kDt, command(k), f.stuck()));
  }
  f.finish(kSteps * kDt, nullptr);
  return {p.state(), f.json()};
}

cfg::FaultEntry stuck(cfg::FaultKind kind, int slot, double start_s, double end_s, double level = 0.0) {
  cfg::FaultEntry e;
  e.kind = kind;
  e.follower = 1;
  e.slot = slot;
  e.start = start_s;
  e.end = end_s;
  e.level = level;
  return e;
}

TEST(ThrusterFaults, StuckOffRemovesExactlyTheCommandedImpulseOfItsWindow) {
  constexpr int kSlot = 2;  // -x_b (fsw/interfaces/thruster_layout.hpp)
  const double start_s = 1.0, end_s = 3.0;
  const Flight nominal = fly(free_space(), {});
  const Flight faulty = fly(free_space(), {stuck(cfg::FaultKind::kThrusterStuckOff, kSlot, start_s, end_s)});
  // The impulse the commands asked of the slot over the window's steps (start <= k dt < end).
  double missing = 0.0;
  int steps = 0;
  for (int k = 0; k < kSteps; ++k) {
    if (k * kDt >= start_s && k * kDt < end_s) {
      missing += command(k)[kSlot] * kDt;
      ++steps;
    }
  }
  ASSERT_EQ(steps, 20);
  ASSERT_GT(missing, 0.0);
  ASSERT_EQ(nominal.faults.size(), 0u);
  const nlohmann::json& f = faulty.faults.at(0);
  EXPECT_EQ(f["kind"], "thruster_stuck_off");
  EXPECT_EQ(f["slot"], kSlot);
  EXPECT_EQ(f["delivered_impulse_N_s"].get<double>(), 0.0);  // exactly: nothing while commanded > 0
  EXPECT_NEAR(f["commanded_impulse_N_s"].get<double>(), missing, 1e-15);
  EXPECT_NEAR(f["impulse_change_N_s"].get<double>(), -missing, 1e-15);
  EXPECT_DOUBLE_EQ(f["active_from_s"].get<double>(), start_s);
  EXPECT_NEAR(f["active_to_s"].get<double>(), end_s, 1e-12);
  // Delta-v: the nominal run is faster along the slot's direction (-x) by missing / m, and only there.
  const Vec3 dv = nominal.end.Xd - faulty.end.Xd;
  EXPECT_NEAR(dv(0), -missing / kMass, 1e-14);
  EXPECT_NEAR(dv(1), 0.0, 1e-14);
  EXPECT_NEAR(dv(2), 0.0, 1e-14);
  EXPECT_GT(std::fabs(dv(0)), 1e-3);  // the effect is far above the tolerance
}

TEST(ThrusterFaults, StuckOnDeliversLevelTimesMaxThrustOverItsWindowWhateverTheCommand) {
  constexpr int kSlot = 5;  // +y_b
  const double start_s = 2.0, end_s = 4.45, level = 0.4;
  fsw::sim::PlantConfig c = free_space();
  c.thrust_scale_error[kSlot] = 0.1;  // the stuck thrust is what it delivers: no scale error
  const Flight nominal = fly(c, {});
  const Flight faulty = fly(c, {stuck(cfg::FaultKind::kThrusterStuckOn, kSlot, start_s, end_s, level)});
  const nlohmann::json& f = faulty.faults.at(0);
  const double expected = level * kMaxThrust * (end_s - start_s);
  EXPECT_NEAR(f["delivered_impulse_N_s"].get<double>(), expected, level * kMaxThrust * kDt);
  double commanded = 0.0;  // what the slot would have delivered: command x (1 + scale error) x dt
  for (int k = 20; k < 45; ++k) commanded += command(k)[kSlot] * 1.1 * kDt;
  EXPECT_NEAR(f["commanded_impulse_N_s"].get<double>(), commanded, 1e-15);
  const double change = f["impulse_change_N_s"].get<double>();
  EXPECT_NEAR(change, f["delivered_impulse_N_s"].get<double>() - commanded, 1e-15);
  // The follower's velocity changes by that impulse along +y, to RK4's exactness.
  const Vec3 dv = faulty.end.Xd - nominal.end.Xd;
  EXPECT_NEAR(dv(1), change / kMass, 1e-14);
  EXPECT_NEAR(dv(0), 0.0, 1e-14);
  EXPECT_NEAR(dv(2), 0.0, 1e-14);
}

// One follower's fault acts on that follower only: follower 2's faults leave follower 1's
// overrides empty, and a fault outside its window forces nothing.
TEST(ThrusterFaults, AFaultActsOnItsFollowerAndWindowOnly) {
  std::vector<cfg::FaultEntry> all{stuck(cfg::FaultKind::kThrusterStuckOn, 0, 1.0, 2.0, 1.0)};
  all[0].follower = 2;
  fsw::sim::FollowerFaults f1(1, all, kMaxThrust), f2(2, all, kMaxThrust);
  EXPECT_TRUE(f1.empty());
  f1.begin_step(1.5, nullptr);
  f2.begin_step(1.5, nullptr);
  EXPECT_FALSE(f1.stuck().forced[0]);
  EXPECT_TRUE(f2.stuck().forced[0]);
  EXPECT_EQ(f2.stuck().thrust[0], kMaxThrust);
  f2.begin_step(2.0, nullptr);
  EXPECT_FALSE(f2.stuck().forced[0]);
}

}  // namespace
