// The closed form of Eqs. (55)-(63) against the generic Udwadia-Kalaba forms (Eq. 54 and the
// SVD pseudo-inverse of Eq. 11a), Gauss's principle, the simplified Eqs. (65)-(69), the
// three-constraint case of Eq. (75), and the failure statuses.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "support/generic_pinv.hpp"
#include "unit/control_law_fixture.hpp"

namespace {

namespace fk = fsw::gnc::fk;
using fsw::gnc::Vec;
using fsw::gnc::Vec3;
using fsw::gnc::Vec4;

Vec<7> closed_q(const fk::ControlLawResult& r) {
  Vec<7> q;
  q << r.force, r.torque_quat;
  return q;
}

template <int S>
void expect_closed_equals_generic(const fk::OrbitConstraintRows<S>& orbit,
                                  const fsw::test::LawPieces& p, double* worst) {
  fk::ControlLawResult r;
  ASSERT_EQ(fk::closed_form_control<S>(orbit, p.att, p.plant, &r), fsw::gnc::Status::kOk);
  Vec<7> g;
  ASSERT_EQ(fk::generic_control<S>(orbit, p.att, p.plant, &g), fsw::gnc::Status::kOk);
  const Vec<7> c = closed_q(r);
  const double rel = (c - g).norm() / g.norm();
  *worst = std::max(*worst, rel);
  EXPECT_LT(rel, 1e-9);
  // The controlled accelerations of Eq. (70) satisfy every constraint: A q'' = b.
  const auto f = fk::assemble_full_system<S>(orbit, p.att, p.plant);
  Vec<7> qdd;
  qdd << r.accel_X, r.accel_u;
  const Vec<S + 3> resid = f.A * qdd - f.b;
  for (int i = 0; i < S + 3; ++i) {
    EXPECT_LT(std::abs(resid(i)), 1e-9 * (f.A.row(i).norm() * qdd.norm() + std::abs(f.b(i))));
  }
}

TEST(ControlLaw, ClosedFormEqualsGenericUdwadiaKalabaAt1000States) {
  fsw::test::FormationStateGenerator gen(20130101);
  double worst2 = 0.0, worst3 = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto p = fsw::test::law_pieces(gen.next());
    expect_closed_equals_generic<2>(p.pco, p, &worst2);
    expect_closed_equals_generic<3>(p.three, p, &worst3);
  }
  RecordProperty("worst_relative_difference_s2", std::to_string(worst2));
  RecordProperty("worst_relative_difference_s3", std::to_string(worst3));
}

TEST(ControlLaw, Eq54EqualsEq11aPseudoInverse) {
  fsw::test::FormationStateGenerator gen(7);
  for (int k = 0; k < 100; ++k) {
    const auto p = fsw::test::law_pieces(gen.next());
    const auto f = fk::assemble_full_system<2>(p.pco, p.att, p.plant);
    Vec<7> g;
    ASSERT_EQ(fk::generic_control<2>(p.pco, p.att, p.plant, &g), fsw::gnc::Status::kOk);
    const Eigen::MatrixXd M = f.M_inv.inverse();
    const Eigen::VectorXd q = fsw::test::udwadia_kalaba_pinv(f.A, f.b, M, f.a);
    EXPECT_LT((q - g).norm(), 1e-7 * g.norm());
  }
}

TEST(ControlLaw, GaussPrincipleQcMinimisesTheWeightedNorm) {
  // Any other force satisfying A (a + M^-1 Q) = b is Q = Q^C + M v with A v = 0; then
  // Q^T M^-1 Q = Qc^T M^-1 Qc + v^T M v (the cross term Qc^T v = lambda^T A v vanishes).
  fsw::test::FormationStateGenerator gen(99);
  for (int k = 0; k < 50; ++k) {
    const auto p = fsw::test::law_pieces(gen.next());
    const auto f = fk::assemble_full_system<2>(p.pco, p.att, p.plant);
    fk::ControlLawResult r;
    ASSERT_EQ(fk::closed_form_control<2>(p.pco, p.att, p.plant, &r), fsw::gnc::Status::kOk);
    const Vec<7> qc = closed_q(r);
    const Eigen::Matrix<double, 7, 7> M = f.M_inv.inverse();
    const double cost_c = qc.dot(f.M_inv * qc);
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(f.A);
    const Eigen::MatrixXd null = lu.kernel();  // 7 x 2
    ASSERT_EQ(null.cols(), 2);
    for (int j = 0; j < 20; ++j) {
      const Eigen::VectorXd z = Eigen::VectorXd::Random(null.cols());
      const Vec<7> v = (null * z).normalized() * qc.norm() / M.norm() * 1e-3;
      const Vec<7> q = qc + M * v;
      EXPECT_LT((f.A * (f.a + f.M_inv * q) - f.b).norm(), 1e-9 * f.b.norm() + 1e-12);
      const double cost = q.dot(f.M_inv * q);
      EXPECT_GT(cost, cost_c);
      EXPECT_NEAR(cost - cost_c, v.dot(M * v), 1e-6 * v.dot(M * v) + 1e-14 * cost_c);
    }
  }
}

TEST(ControlLaw, SimplifiedFormEq69EqualsEq63WhenAttitudeConstraintsHold) {
  fsw::test::FormationStateGenerator gen(42);
  for (int k = 0; k < 200; ++k) {
    auto s = gen.next();
    // Point body z exactly at the target: rotate the quaternion so that T3 = xi/|xi|, and
    // make u.u' = 0 so that phi5 = phi5' = 0.
    const Vec3 xi = (s.target.pos - s.follower.X).normalized();
    const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), xi);
    // Eq. (42) is T(u) = R(u)^T with R Eigen's body->ECI matrix of (w, x, y, z) = u, so the
    // body z axis in ECI, T3^T = R(u) e_z, is xi when u = q.
    s.follower.u = Vec4(q.w(), q.x(), q.y(), q.z());
    s.follower.ud -= s.follower.ud.dot(s.follower.u) * s.follower.u;
    const auto p = fsw::test::law_pieces(s);
    ASSERT_LT(p.att.phi.head<2>().norm(), 1e-9);
    fk::ControlLawResult general, simple;
    ASSERT_EQ(fk::closed_form_control<2>(p.pco, p.att, p.plant, &general), fsw::gnc::Status::kOk);
    ASSERT_EQ(fk::closed_form_control_attitude_met<2>(p.pco, p.att, p.plant, &simple),
              fsw::gnc::Status::kOk);
    EXPECT_LT((general.force - simple.force).norm(), 1e-9 * general.force.norm());
    EXPECT_LT((general.torque_body - simple.torque_body).norm(), 1e-7 * general.torque_body.norm() + 1e-15);
    // Section V: with the pointing met, the z torque vanishes (third row of E1 A22^T is zero).
    EXPECT_LT(std::abs(simple.torque_body.z()), 1e-6 * simple.torque_body.norm() + 1e-15);
  }
}

TEST(ControlLaw, ThreeOrbitalConstraintsSeparateAttitudeEq75) {
  fsw::test::FormationStateGenerator gen(3);
  for (int k = 0; k < 200; ++k) {
    const auto p = fsw::test::law_pieces(gen.next());
    fk::ControlLawResult r;
    ASSERT_EQ(fk::closed_form_control<3>(p.three, p.att, p.plant, &r), fsw::gnc::Status::kOk);
    EXPECT_LT(r.P1.norm(), 1e-12);  // P1 = 0 (Section IV, case 1)
    EXPECT_EQ(r.separation_rank, 0);
    const Vec3 f75 = p.plant.mass * (p.three.A11.inverse() * p.three.b1 - p.plant.a1);  // Eq. (75)
    EXPECT_LT((r.force - f75).norm(), 1e-9 * f75.norm());
  }
}

TEST(ControlLaw, RankOfP1A21tIsOneForThePco) {
  fsw::test::FormationStateGenerator gen(5);
  for (int k = 0; k < 200; ++k) {
    const auto p = fsw::test::law_pieces(gen.next());
    fk::ControlLawResult r;
    ASSERT_EQ(fk::closed_form_control<2>(p.pco, p.att, p.plant, &r), fsw::gnc::Status::kOk);
    const Eigen::JacobiSVD<fsw::gnc::Mat3> svd(r.P1 * p.att.A21.transpose());
    const Vec3 sv = svd.singularValues();
    EXPECT_EQ(r.separation_rank, (sv.array() > 1e-9).count());
    EXPECT_EQ(r.separation_rank, 1);
  }
}

// --- failure statuses of the top-level entry point --------------------------------------

struct Case {
  fk::FormationKeepingConfig config;
  fsw::test::RandomFormationState s;
};

Case nominal() {
  fsw::test::FormationStateGenerator gen(11);
  return Case{fsw::test::section_v_config(), gen.next()};
}

fsw::gnc::Status run(const Case& c, fk::ControlOutput* out) {
  return fk::evaluate_formation_keeping(c.config, 0.0, c.s.leader, c.s.follower, c.s.target, out);
}

void expect_safe_zero(const fk::ControlOutput& out) {
  EXPECT_TRUE(out.force_eci.isZero(0.0));
  EXPECT_TRUE(out.torque_body.isZero(0.0));
  EXPECT_TRUE(out.accel_X.allFinite());
}

TEST(FormationKeeping, NominalStateEvaluates) {
  const Case c = nominal();
  fk::ControlOutput out;
  ASSERT_EQ(run(c, &out), fsw::gnc::Status::kOk);
  EXPECT_TRUE(out.force_eci.allFinite());
  EXPECT_GT(out.force_eci.norm(), 0.0);
  EXPECT_EQ(out.num_constraints, 5);
}

TEST(FormationKeeping, NanInputIsRejected) {
  Case c = nominal();
  c.s.follower.Xd.y() = std::numeric_limits<double>::quiet_NaN();
  fk::ControlOutput out;
  EXPECT_EQ(run(c, &out), fsw::gnc::Status::kInvalidInput);
  expect_safe_zero(out);
  c = nominal();
  c.config.mass = -1.0;
  EXPECT_EQ(run(c, &out), fsw::gnc::Status::kInvalidInput);
}

TEST(FormationKeeping, NonUnitQuaternionIsRejected) {
  Case c = nominal();
  c.s.follower.u *= 1.01;
  fk::ControlOutput out;
  EXPECT_EQ(run(c, &out), fsw::gnc::Status::kNonUnitQuaternion);
  expect_safe_zero(out);
}

TEST(FormationKeeping, NinetyDegreePointingIsSingular) {
  Case c = nominal();
  // Body z perpendicular to the line of sight: T3 xi = 0 (Appendix A).
  const Vec3 xi = (c.s.target.pos - c.s.follower.X).normalized();
  const Vec3 perp = xi.unitOrthogonal();
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), perp);
  c.s.follower.u = Vec4(q.w(), q.x(), q.y(), q.z());
  fk::ControlOutput out;
  EXPECT_EQ(run(c, &out), fsw::gnc::Status::kPointingSingular);
  expect_safe_zero(out);
  EXPECT_NEAR(out.errors.e3_deg, 90.0, 1e-6);
}

TEST(FormationKeeping, FollowerOnTheLeaderMakesOrbitConstraintsSingular) {
  Case c = nominal();
  c.s.follower.X = c.s.leader.r;  // y = z = 0: the circle row of A11 vanishes
  c.s.target.pos = c.s.leader.r + Vec3(0, 0, 1000.0);
  c.s.follower.u = Vec4(1, 0, 0, 0);
  c.s.follower.Xd = c.s.leader.v;
  fk::ControlOutput out;
  EXPECT_EQ(run(c, &out), fsw::gnc::Status::kSingularOrbitConstraints);
  expect_safe_zero(out);
}

}  // namespace
