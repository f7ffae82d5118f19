#include "gnc/formation_keeping/control_law.hpp"

#include "gnc/common/spd_inverse.hpp"

namespace fsw::gnc::fk {
namespace {

// rank(P1 A21^T) without an SVD: P1 is the orthogonal projector on null(A11), of rank 3 - s.
// For s = 3, P1 = 0 (rank 0). For s = 2, P1 = n n^T with |n| = 1, so P1 A21^T = n (A21 n)^T has
// rank 1 unless A21 n = 0 (Table 1).
template <int S>
int separation_rank(const Mat3& P1, const Mat3& A21) {
  static_assert(S == 2 || S == 3, "s = 2 or 3 orbital constraints");
  if constexpr (S == 3) {
    return 0;
  } else {
    Eigen::Index k = 0;
    P1.colwise().norm().maxCoeff(&k);
    const Vec3 n = P1.col(k).normalized();
    return (A21 * n).norm() > 1e-9 ? 1 : 0;
  }
}

// The orbit constraints' projector P1 (Eq. 57) and the acceleration alpha0 that meets them
// (Eq. 58), shared by the general and the simplified closed forms.
struct OrbitProjection {
  Mat3 P1;
  Vec3 alpha0;
};

template <int S>
bool orbit_projectors(const OrbitConstraintRows<S>& orbit, const Vec3& a1, OrbitProjection* op) {
  Mat<S, S> gram_inv;
  const Mat<S, S> gram = orbit.A11 * orbit.A11.transpose();
  if (!spd_inverse<S>(gram, &gram_inv)) {
    return false;
  }
  const Mat<3, S> a11_pinv = orbit.A11.transpose() * gram_inv;  // A11^+ (full row rank)
  op->P1 = Mat3::Identity() - a11_pinv * orbit.A11;              // Eq. (57)
  op->alpha0 = a11_pinv * (orbit.b1 - orbit.A11 * a1);          // Eq. (58)
  return true;
}

// Runs body(P1, alpha0) when the orbit rows have full rank, the common first step of both
// closed forms.
template <int S, typename Body>
Status with_orbit_projection(const OrbitConstraintRows<S>& orbit, const UnconstrainedPlant& plant, Body body) {
  OrbitProjection op;
  if (!orbit_projectors<S>(orbit, plant.a1, &op)) {
    return Status::kSingularOrbitConstraints;
  }
  return body(op.P1, op.alpha0);
}

// Common tail of Eqs. (55)-(56) / (65)-(66) and the accelerations of Eqs. (70) / (71).
template <int S>
void fill_result(const UnconstrainedPlant& plant, const Mat3& P1, const Vec3& alpha0,
                 const Vec3& sep, const Vec4& torque_quat, const Mat3& A21, ControlLawResult* out) {
  const double m = plant.mass;
  out->force = m * alpha0 + m * sep;                     // Eq. (55) / (65)
  out->torque_quat = torque_quat;                        // Eq. (56)
  out->torque_body = 0.5 * plant.E1 * torque_quat;       // Eq. (32): lower row of Eq. (63) / (66)
  out->alpha0 = alpha0;
  out->P1 = P1;
  out->separation = sep;
  out->separation_rank = separation_rank<S>(P1, A21);
  out->accel_X = plant.a1 + alpha0 + sep;                // Eq. (70) / (71)
  out->accel_u = plant.a2 + plant.Mu_inv * torque_quat;
}

}  // namespace

template <int S>
Status closed_form_control(const OrbitConstraintRows<S>& orbit, const AttitudeConstraintRows& att,
                           const UnconstrainedPlant& plant, ControlLawResult* out) {
  return with_orbit_projection<S>(orbit, plant, [&](const Mat3& P1, const Vec3& alpha0) {
    const double m = plant.mass;
    // Eq. (58): D = (A21 P1 A21^T + m A22 Mu^-1 A22^T)^-1
    const Mat3 d_inv = att.A21 * P1 * att.A21.transpose() +
                       m * att.A22 * plant.Mu_inv * att.A22.transpose();
    Mat3 D;
    if (!spd_inverse<3>(d_inv, &D)) {
      return Status::kPointingSingular;
    }
    // Eq. (59)
    const Vec3 alpha0A = D * (att.b2 - att.A21 * plant.a1 - att.A22 * plant.a2 - att.A21 * alpha0);
    const Vec3 sep = P1 * att.A21.transpose() * alpha0A;
    // Eq. (70) is written here with the unbarred A21, A22 of Eq. (63) (the print mixes barred and
    // unbarred matrices): X'' = a1 + alpha0 + P1 A21^T alpha0A, u'' = a2 + Mu^-1 Gamma_u^C.
    fill_result<S>(plant, P1, alpha0, sep, m * att.A22.transpose() * alpha0A, att.A21, out);
    out->alpha0A = alpha0A;
    return Status::kOk;
  });
}

template <int S>
Status closed_form_control_attitude_met(const OrbitConstraintRows<S>& orbit,
                                        const AttitudeConstraintRows& att,
                                        const UnconstrainedPlant& plant, ControlLawResult* out) {
  return with_orbit_projection<S>(orbit, plant, [&](const Mat3& P1, const Vec3& alpha0) {
    const double m = plant.mass;
    const Mat<2, 3> A21b = att.A21.topRows<2>();
    const Mat<2, 4> A22b = att.A22.topRows<2>();
    const Vec2 b2b = att.b2.head<2>();
    const Mat<2, 3> A22E1t = A22b * plant.E1.transpose();
    // Eq. (67): Dbar = (A21b P1 A21b^T + m/4 A22b E1^T J^-1 E1 A22b^T)^-1
    const Mat2 d_inv = A21b * P1 * A21b.transpose() +
                       0.25 * m * A22E1t * plant.inertia.cwiseInverse().asDiagonal() *
                           A22E1t.transpose();
    Mat2 Db;
    if (!spd_inverse<2>(d_inv, &Db)) {
      return Status::kPointingSingular;
    }
    const Vec2 alpha0Ab = Db * (b2b - A21b * plant.a1 - A22b * plant.a2 - A21b * alpha0);  // Eq. (67)
    const Vec3 sep = P1 * A21b.transpose() * alpha0Ab;
    // Eq. (66): Gamma^C = m/2 E1 A22b^T alpha0Ab, i.e. Eq. (32) of Gamma_u = m A22b^T alpha0Ab.
    fill_result<S>(plant, P1, alpha0, sep, m * A22b.transpose() * alpha0Ab, att.A21, out);
    out->alpha0A << alpha0Ab, 0.0;
    return Status::kOk;
  });
}

template <int S>
FullConstraintSystem<S> assemble_full_system(const OrbitConstraintRows<S>& orbit,
                                             const AttitudeConstraintRows& att,
                                             const UnconstrainedPlant& plant) {
  FullConstraintSystem<S> f;
  // Eq. (53): A = [A11 0; A21 A22], b = [b1; b2]
  f.A.template block<S, 3>(0, 0) = orbit.A11;
  f.A.template block<3, 3>(S, 0) = att.A21;
  f.A.template block<3, 4>(S, 3) = att.A22;
  f.b.template head<S>() = orbit.b1;
  f.b.template tail<3>() = att.b2;
  // Eq. (30): M = diag(m I, M_u); Eq. (29): a = [a1; a2]
  f.M_inv.template block<3, 3>(0, 0) = Mat3::Identity() / plant.mass;
  f.M_inv.template block<4, 4>(3, 3) = plant.Mu_inv;
  f.a << plant.a1, plant.a2;
  return f;
}

template <int S>
Status generic_control(const OrbitConstraintRows<S>& orbit, const AttitudeConstraintRows& att,
                       const UnconstrainedPlant& plant, Vec<7>* q_control) {
  const FullConstraintSystem<S> f = assemble_full_system<S>(orbit, att, plant);
  Mat<S + 3, S + 3> k_inv;
  if (!spd_inverse<S + 3>(f.A * f.M_inv * f.A.transpose(), &k_inv)) {
    return Status::kSingularMatrix;
  }
  *q_control = f.A.transpose() * k_inv * (f.b - f.A * f.a);  // Eq. (54)
  return Status::kOk;
}

template Status closed_form_control<2>(const OrbitConstraintRows<2>&, const AttitudeConstraintRows&,
                                       const UnconstrainedPlant&, ControlLawResult*);
template Status closed_form_control<3>(const OrbitConstraintRows<3>&, const AttitudeConstraintRows&,
                                       const UnconstrainedPlant&, ControlLawResult*);
template Status closed_form_control_attitude_met<2>(const OrbitConstraintRows<2>&,
                                                    const AttitudeConstraintRows&,
                                                    const UnconstrainedPlant&, ControlLawResult*);
template Status closed_form_control_attitude_met<3>(const OrbitConstraintRows<3>&,
                                                    const AttitudeConstraintRows&,
                                                    const UnconstrainedPlant&, ControlLawResult*);
template Status generic_control<2>(const OrbitConstraintRows<2>&, const AttitudeConstraintRows&,
                                   const UnconstrainedPlant&, Vec<7>*);
template Status generic_control<3>(const OrbitConstraintRows<3>&, const AttitudeConstraintRows&,
                                   const UnconstrainedPlant&, Vec<7>*);
template FullConstraintSystem<2> assemble_full_system<2>(const OrbitConstraintRows<2>&,
                                                         const AttitudeConstraintRows&,
                                                         const UnconstrainedPlant&);
template FullConstraintSystem<3> assemble_full_system<3>(const OrbitConstraintRows<3>&,
                                                         const AttitudeConstraintRows&,
                                                         const UnconstrainedPlant&);

}  // namespace fsw::gnc::fk
