#include <gtest/gtest.h>

#include <cmath>

#include "executive/allocation.hpp"
#include "gnc/attitude/quaternion.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/orbit/earth_gravity.hpp"
#include "plant/plant.hpp"
#include "reference/cho2013_scenario.hpp"

namespace {

using fsw::gnc::Vec3;
using fsw::gnc::Vec4;

struct Scenario {
  fsw::sim::Cho2013Scenario sc = fsw::sim::load_cho2013_scenario(fsw::sim::default_cho2013_scenario_path());
  fsw::sim::InitialConditions ic = fsw::sim::initial_conditions(sc);
  fsw::sim::PlantState s0() const {
    fsw::sim::PlantState s;
    s.leader_r = ic.leader_r;
    s.leader_v = ic.leader_v;
    s.X = ic.X;
    s.Xd = ic.Xd;
    s.u = ic.u;
    s.w = fsw::gnc::body_rate(ic.u, ic.ud);
    return s;
  }
  fsw::gnc::fk::FormationKeepingConfig fk() const {
    fsw::gnc::fk::FormationKeepingConfig c;
    c.mass = sc.mass;
    c.inertia = sc.inertia;
    c.j0 = sc.j0;
    c.rho0 = sc.rho0;
    for (auto& g : c.gains) {
      g.alpha = sc.alpha;
      g.beta = sc.beta;
    }
    return c;
  }
};

TEST(Plant, InitialStateMatchesEq87) {
  Scenario st;
  // Eq. (87), printed to 8 significant digits.
  EXPECT_NEAR(st.ic.X(0), 6.2162748e6, 1.0);
  EXPECT_NEAR(st.ic.X(1), 3.5893689e6, 1.0);
  EXPECT_NEAR(st.ic.X(2), 1.9696396e3, 1e-3);
  EXPECT_NEAR(st.ic.Xd(0), -646.8736516, 1e-6);
  EXPECT_NEAR(st.ic.Xd(1), 1118.3457218, 1e-6);
  EXPECT_NEAR(st.ic.Xd(2), 7338.9841623, 1e-6);
}

TEST(Plant, FreeLeaderKeepsEnergyUnderJ2) {
  // Without thrust the J2 energy integral is conserved; RK4 at 10 ms keeps it to ~1e-12 relative.
  Scenario st;
  fsw::sim::PlantConfig pc;
  pc.substeps = 10;
  fsw::sim::Plant p(pc, st.s0());
  auto energy = [](const Vec3& r, const Vec3& v) {
    const double gm = fsw::gnc::earth::kGM, re = fsw::gnc::earth::kRadius, j2 = fsw::gnc::earth::kJ2;
    const double rn = r.norm();
    const double s = r(2) / rn;
    return 0.5 * v.squaredNorm() - gm / rn + gm * j2 * re * re / (2 * rn * rn * rn) * (3 * s * s - 1);
  };
  const double e0 = energy(p.state().leader_r, p.state().leader_v);
  std::array<double, fsw::interfaces::kNumThrusters> zero{};
  for (int k = 0; k < 6000; ++k) {
    (void)p.advance(0.1, zero);
  }
  const double e1 = energy(p.state().leader_r, p.state().leader_v);
  EXPECT_LT(std::fabs((e1 - e0) / e0), 1e-11);
  EXPECT_NEAR(p.state().u.norm(), 1.0, 1e-14);
}

TEST(Plant, ThrusterWrenchReproducesTheLawsAccelerations) {
  // The plant must realise exactly the accelerations the law assumes (Eq. 70): apply the law's
  // force and torque through the allocator and the thrusters, and compare the plant's
  // accelerations (finite difference over a short step) with out.accel_X and out.accel_u.
  Scenario st;
  const auto s = st.s0();
  fsw::gnc::fk::LeaderState L{s.leader_r, s.leader_v};
  const Vec4 ud = 0.5 * fsw::gnc::quat_E1(s.u).transpose() * s.w;
  fsw::gnc::fk::FollowerState F{s.X, s.Xd, s.u, ud};
  fsw::gnc::fk::TargetState T{s.leader_r, s.leader_v, fsw::gnc::gravity_j2(s.leader_r)};
  fsw::gnc::fk::ControlOutput out;
  ASSERT_EQ(fsw::gnc::fk::evaluate_formation_keeping(st.fk(), 0.0, L, F, T, &out), fsw::gnc::Status::kOk);
  const Vec3 f_body = fsw::gnc::quat_T(s.u) * out.force_eci;
  const auto a = fsw::executive::allocate(f_body, out.torque_body, 1.0);
  ASSERT_EQ(a.status, fsw::executive::AllocationStatus::kOk);
  const auto w = fsw::interfaces::thruster_wrench(a.thrust);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(w.force[static_cast<std::size_t>(i)], f_body(i), 1e-15);
    EXPECT_NEAR(w.torque[static_cast<std::size_t>(i)], out.torque_body(i), 1e-15);
  }
  fsw::sim::PlantConfig pc;
  pc.substeps = 1;
  const double h = 1e-3;
  fsw::sim::Plant p(pc, s);
  (void)p.advance(h, a.thrust);
  const Vec3 acc = (p.state().Xd - s.Xd) / h;
  EXPECT_LT((acc - out.accel_X).norm(), 1e-6 * out.accel_X.norm());
  const Vec4 ud1 = p.quaternion_rate();
  const Vec4 udd = (ud1 - ud) / h;
  EXPECT_LT((udd - out.accel_u).norm(), 1e-3 * out.accel_u.norm() + 1e-12)
      << "plant u''=" << udd.transpose() << " law u''=" << out.accel_u.transpose();
}

TEST(Plant, ThrustScaleErrorScalesTheDeliveredForce) {
  // Thrusters 0 and 1 (+x_b at +-y_b arms) both delivering (1 + e) times F: a pure force, no
  // torque; from rest in attitude (omega = 0) x_b stays fixed in ECI, so the velocity change of
  // one step differs from the nominal plant's by exactly e 2F/m dt along x_b (gravity's part of
  // the difference is of order 2 n^2 (a dt^2 / 2) dt ~ 1e-13 m/s against 1.5e-5 m/s).
  Scenario st;
  fsw::sim::PlantState s0 = st.s0();
  s0.w = Vec3::Zero();
  const double e = -0.1, F = 0.005, dt = 0.1;
  fsw::sim::PlantConfig nominal;
  fsw::sim::PlantConfig scaled = nominal;
  scaled.thrust_scale_error[0] = e;
  scaled.thrust_scale_error[1] = e;
  std::array<double, fsw::interfaces::kNumThrusters> thrust{};
  thrust[0] = thrust[1] = F;
  fsw::sim::Plant a(nominal, s0), b(scaled, s0);
  const auto use_a = a.advance(dt, thrust);
  const auto use_b = b.advance(dt, thrust);
  EXPECT_DOUBLE_EQ(use_b.impulse, 2 * (1 + e) * F * dt);
  EXPECT_DOUBLE_EQ(use_b.delta_v, 2 * (1 + e) * F / nominal.mass * dt);
  EXPECT_DOUBLE_EQ(use_a.delta_v, 2 * F / nominal.mass * dt);
  EXPECT_FALSE(use_b.limited) << "a scale error is not a thrust limit";
  EXPECT_EQ(a.state().u, b.state().u);
  EXPECT_EQ(a.state().w, b.state().w);
  const Vec3 x_b_eci = fsw::gnc::quat_T(s0.u).transpose() * Vec3::UnitX() / s0.u.squaredNorm();
  const Vec3 dv = b.state().Xd - a.state().Xd;
  const Vec3 expected = e * 2 * F / nominal.mass * dt * x_b_eci;
  EXPECT_LT((dv - expected).norm(), 1e-6 * expected.norm()) << dv.transpose() << " vs " << expected.transpose();
}

TEST(Plant, MisalignedDirectionIsTheRotationAboutTheTiltAxes) {
  // Independent truth: Eigen's angle-axis rotation matrix about theta = a e_{k+1} + b e_{k+2}.
  const double a = 0.03, b = -0.02;
  for (const auto& g : fsw::interfaces::kThrusterLayout) {
    const Vec3 d(g.direction[0], g.direction[1], g.direction[2]);
    int k = 0;
    d.cwiseAbs().maxCoeff(&k);
    Vec3 theta = Vec3::Zero();
    theta((k + 1) % 3) = a;
    theta((k + 2) % 3) = b;
    const Vec3 truth = Eigen::AngleAxisd(theta.norm(), theta.normalized()).toRotationMatrix() * d;
    const Vec3 got = fsw::sim::misaligned_direction(d, a, b);
    EXPECT_LT((got - truth).norm(), 1e-15);
    EXPECT_NEAR(std::acos(got.dot(d)), std::hypot(a, b), 1e-12);  // tilted by |theta|, still unit
    EXPECT_NEAR(got.norm(), 1.0, 1e-15);
  }
  EXPECT_EQ(fsw::sim::misaligned_direction(Vec3::UnitY(), 0.0, 0.0), Vec3::UnitY());
}

TEST(Plant, ThrustMisalignmentTurnsTheForceAndMakesTheTorqueOfTheTiltedForce) {
  // Thruster 0 alone (+x_b at arm +y_b): from rest in attitude, one step's velocity change
  // differs from the aligned plant's by F/m dt (d' - d) in ECI (gravity cancels as in the scale
  // test), and the body rate after the step is J^-1 (r x F d') dt. Neither is exact: the torque
  // turns each body by about tau/J dt^2 / 6 ~ 1e-6 rad on average during the step (F = 8 mN,
  // 0.15 m, J = 1.88 kg m^2), which moves the ECI force by that fraction of F/m dt, i.e. ~2e-5
  // of the difference |d' - d| = 0.054 (bound 1e-4); and omega x J omega, with omega off the
  // principal axes by the tilt, is ~5e-8 of J omega' at the step's end (bound 1e-6).
  Scenario st;
  fsw::sim::PlantState s0 = st.s0();
  s0.w = Vec3::Zero();
  const double a = 0.05, b = 0.02, F = 0.008, dt = 0.1;
  fsw::sim::PlantConfig aligned;
  fsw::sim::PlantConfig tilted = aligned;
  tilted.thrust_misalignment_a[0] = a;
  tilted.thrust_misalignment_b[0] = b;
  std::array<double, fsw::interfaces::kNumThrusters> thrust{};
  thrust[0] = F;
  fsw::sim::Plant pa(aligned, s0), pb(tilted, s0);
  const auto use_a = pa.advance(dt, thrust);
  const auto use_b = pb.advance(dt, thrust);
  EXPECT_DOUBLE_EQ(use_b.impulse, use_a.impulse);
  EXPECT_NEAR(use_b.delta_v, use_a.delta_v, 1e-15) << "a tilt turns the force, it does not scale it";
  const Vec3 d = Vec3::UnitX();
  const Vec3 d_tilted = Eigen::AngleAxisd(std::hypot(a, b), Vec3(0, a, b).normalized()).toRotationMatrix() * d;
  const fsw::gnc::Mat3 body_to_eci = fsw::gnc::quat_T(s0.u).transpose() / s0.u.squaredNorm();
  const Vec3 expected_dv = F / aligned.mass * dt * body_to_eci * (d_tilted - d);
  const Vec3 dv = pb.state().Xd - pa.state().Xd;
  EXPECT_LT((dv - expected_dv).norm(), 1e-4 * expected_dv.norm()) << dv.transpose() << " vs " << expected_dv.transpose();
  const Vec3 r(0.0, fsw::interfaces::kThrusterArmM, 0.0);
  const Vec3 expected_w = (r.cross(F * d_tilted)).cwiseQuotient(aligned.inertia) * dt;
  EXPECT_LT((pb.state().w - expected_w).norm(), 1e-6 * expected_w.norm()) << pb.state().w.transpose();
}

}  // namespace
