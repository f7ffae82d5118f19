// Re-planning a reconfiguration from the measured state (fsw/gnc/reconfiguration/replan.hpp),
// against the paper's own planning done directly: the case-1 initial state (Sec. 4) coasted by
// HCW to the command time, with the body inertially fixed on Psi = 0 (Eq. 36 with the paper's
// psi_offset = 0), is the measured state. Going back to the epoch, deriving psi_offset from the
// attitude and solving Eq. (77) must give the paper problem's own roots and plan.
#include <gtest/gtest.h>

#include <cmath>

#include "executive/sensor_boundary.hpp"
#include "gnc/common/angles.hpp"
#include "gnc/reconfiguration/replan.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "gnc/reconfiguration/reference_angle.hpp"
#include "plant/reconfig_plant.hpp"
#include "sil_fixture.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

namespace {

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Vec4;
using fsw::gnc::kPi;

struct Paper {
  fsw::executive::ReconfigConfig cfg = fsw::test::reconfig_gnc_config().reconfig;  // case 1 (Sec. 4)
  rc::ReconfigurationProblem pr{};
  Paper() { pr = rc::centred_ellipse_problem(cfg.omega, cfg.x_i, cfg.y_i, cfg.a_final, 0.0); }
  // The packet at t_c: HCW coast from t = 0, body on Psi = Omega t + psi + psi_offset = 0.
  formation_sensor_t packet_at(double t_c) const {
    const double w = cfg.omega;
    fsw::sim::ReconfigState s;
    s.t = t_c;
    s.rel = rc::to_physical(rc::hcw_stm(w, t_c) * pr.x_initial, w);
    s.psi = std::remainder(-w * t_c, 2.0 * kPi);
    s.psi_dot = -w;
    const fsw::sim::ReconfigPlant plant(fsw::test::case1_plant_config(), s);
    auto m = fsw::test::sensor_from(plant.eci_state(), std::llround(t_c / 0.1), 0.1);
    m.t = t_c;
    return m;
  }
};

double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

TEST(ReconfigReplan, FromTheCoastedPaperStateFindsThePapersWindow) {
  const Paper p;
  const double t_c = 5000.0;
  rc::ReplanResult r;
  ASSERT_EQ(rc::replan_reconfiguration(p.cfg.omega, fsw::executive::to_measurement(p.packet_at(t_c)), {1000.0, 13400.0, 10.0}, &r),
            fsw::gnc::Status::kOk);
  EXPECT_EQ(r.epoch, 0.0);
  EXPECT_NEAR(wrap(r.psi_offset), 0.0, 1e-9);
  for (int i = 0; i < 2; ++i) {  // back at t = 0: the printed position (Sec. 4)
    EXPECT_NEAR(r.state_at_epoch(i), i == 0 ? p.cfg.x_i : p.cfg.y_i, 1e-6);
  }
  // The paper problem solved directly: the last root that ends by 5010 + 13400 s.
  rc::EndTimeSolution sol;
  ASSERT_EQ(rc::solve_end_time(p.pr, 5070.0, 5010.0 + 13400.0, sol), fsw::gnc::Status::kOk);
  double best_t0 = 0, best_tf = 0;
  for (std::size_t i = 0; i < sol.count; ++i) {
    if (sol.t0[i] >= t_c + 10.0 && sol.tf[i] > best_tf) {
      best_t0 = sol.t0[i];
      best_tf = sol.tf[i];
    }
  }
  EXPECT_NEAR(r.plan.t0, best_t0, 1e-6);
  EXPECT_NEAR(r.plan.tf, best_tf, 1e-6);
  // Sec. 4 prints t0 = 7036 s, tf = 18396 s; the exact Eq. (77) root is tf = 18385.8 s
  // (elliptic_bc.hpp): the re-planned window is the paper's to within that difference.
  EXPECT_NEAR(r.plan.t0, 7036.0, 15.0);
  EXPECT_NEAR(r.plan.tf, 18396.0, 15.0);
  rc::MinEnergyPlan direct;
  ASSERT_EQ(rc::plan_for_times(p.pr, best_t0, best_tf, direct), fsw::gnc::Status::kOk);
  EXPECT_NEAR(r.plan.cost, direct.cost, 1e-9 * direct.cost);
}

TEST(ReconfigReplan, ThePlannedThrustStartsAlongTheHeldAttitude) {
  // Eq. (75): at t0 the reference direction psi_d is the attitude the body has held inertially
  // since the command, psi(t0) = psi_c - Omega (t0 - t_c). Checked a whole orbit later too,
  // where the plan clock starts at the next epoch.
  const Paper p;
  const double period = 2 * kPi / p.cfg.omega;
  for (double t_c : {5000.0, 5000.0 + period, 3.0 * period - 500.0}) {
    const auto m = p.packet_at(t_c);
    rc::ReplanResult r;
    ASSERT_EQ(rc::replan_reconfiguration(p.cfg.omega, fsw::executive::to_measurement(m), {1500.0, 20000.0, 10.0}, &r), fsw::gnc::Status::kOk)
        << t_c;
    EXPECT_EQ(std::fmod(r.epoch, period) < 1e-6 || period - std::fmod(r.epoch, period) < 1e-6, true);
    const double t0_abs = r.epoch + r.plan.t0;
    EXPECT_GE(t0_abs, t_c + 10.0);
    rc::InputSample in;
    rc::ReferenceAngle ref;
    ASSERT_EQ(rc::evaluate_input(r.plan, r.plan.t0, in), fsw::gnc::Status::kOk);
    ASSERT_EQ(rc::reference_angle(in, ref), fsw::gnc::Status::kOk);
    const double psi_c = std::remainder(-p.cfg.omega * t_c, 2.0 * kPi);
    EXPECT_NEAR(wrap(ref.psi - (psi_c - p.cfg.omega * (t0_abs - t_c))), 0.0, 1e-8) << t_c;
  }
}

TEST(ReconfigReplan, RefusesWhatItCannotPlan) {
  const Paper p;
  rc::ReplanResult r;
  auto m = p.packet_at(5000.0);
  EXPECT_EQ(rc::replan_reconfiguration(p.cfg.omega, fsw::executive::to_measurement(m), {0.0, 9000.0, 10.0}, &r), fsw::gnc::Status::kInvalidInput);
  EXPECT_EQ(rc::replan_reconfiguration(p.cfg.omega, fsw::executive::to_measurement(m), {1000.0, NAN, 10.0}, &r), fsw::gnc::Status::kInvalidInput);
  fsw::executive::ReconfigConfig other = p.cfg;
  other.omega *= 1.05;  // the leader does not move at the configured rate
  EXPECT_EQ(rc::replan_reconfiguration(other.omega, fsw::executive::to_measurement(m), {1000.0, 9000.0, 10.0}, &r), fsw::gnc::Status::kInvalidInput);
}

TEST(ReconfigReplan, TheTelecommandPathEntersReconfigWithoutAllocating) {
  // GncCycle::start_reconfig runs on the control thread: re-planning (two Eq. 77 scans,
  // bisections, the plan) must not touch the heap. Then the plan clock drives RECONFIG.
  const Paper p;
  static fsw::executive::GncCycle gnc;
  fsw::executive::GncConfig cfg = fsw::test::reconfig_gnc_config();
  cfg.initial_mode = fsw::executive::Mode::kStandby;
  ASSERT_TRUE(gnc.init(cfg));
  const auto m = p.packet_at(5000.0);
  ASSERT_EQ(gnc.offer_sensor(m, 0), fsw::io::SensorCheck::kOk);
  static fsw::executive::CycleOutput out;
  gnc.step(0, &out);
  const std::size_t news0 = fsw::test::allocation_count();
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  Eigen::internal::set_is_malloc_allowed(false);
  const bool ok = gnc.start_reconfig(1000.0, 13400.0);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(fsw::test::allocation_count() - news0, 0u);
  EXPECT_EQ(fsw::test::malloc_call_count() - mallocs0, 0u);
  ASSERT_TRUE(ok);
  EXPECT_EQ(gnc.modes().mode(), fsw::executive::Mode::kReconfig);
  EXPECT_EQ(gnc.counters().replans, 1u);
  EXPECT_NEAR(gnc.plan_epoch() + gnc.reconfig_plan().t0, 7036.0, 15.0);
  // A second request while in RECONFIG is refused and changes nothing.
  const double t0 = gnc.reconfig_plan().t0;
  EXPECT_FALSE(gnc.start_reconfig(1500.0, 13400.0));
  EXPECT_EQ(gnc.reconfig_plan().t0, t0);
}

}  // namespace
