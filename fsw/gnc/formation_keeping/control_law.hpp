// The explicit (Udwadia-Kalaba) control force and torque of a follower
// (Cho & Udwadia 2013, Eqs. 54-71), for s = 2 (PCO) or s = 3 orbital constraints.
#pragma once

#include "gnc/common/status.hpp"
#include "gnc/common/types.hpp"
#include "gnc/formation_keeping/attitude_constraints.hpp"
#include "gnc/formation_keeping/orbit_constraints.hpp"

namespace fsw::gnc::fk {

// The unconstrained (uncontrolled) system of Eqs. (29)-(30).
struct UnconstrainedPlant {
  double mass = 0.0;
  Vec3 a1 = Vec3::Zero();        // Eq. (15) at X
  Vec4 a2 = Vec4::Zero();        // Eq. (27)
  Mat4 Mu_inv = Mat4::Zero();    // inverse of M_u = 4 E^T Jhat E
  Mat34 E1 = Mat34::Zero();      // Eq. (21)
  Vec3 inertia = Vec3::Zero();   // J (for Eq. 67)
};

struct ControlLawResult {
  Vec3 force = Vec3::Zero();        // F^C, ECI
  Vec4 torque_quat = Vec4::Zero();  // Gamma_u^C
  Vec3 torque_body = Vec3::Zero();  // Gamma^C (Eq. 32)
  Vec3 alpha0 = Vec3::Zero();       // Eq. (58)
  Vec3 alpha0A = Vec3::Zero();      // Eq. (59) (3-vector; 2 used entries for Eq. 67)
  Mat3 P1 = Mat3::Zero();           // Eq. (57)
  Vec3 separation = Vec3::Zero();   // P1 A21^T alpha_{0,A}, Eq. (74)
  int separation_rank = 0;          // rank(P1 A21^T), Table 1
  Vec3 accel_X = Vec3::Zero();      // Eq. (70), translational part
  Vec4 accel_u = Vec4::Zero();      // Eq. (70), rotational part
};

// General closed form, Eqs. (55)-(59) and (63); accelerations of Eq. (70).
template <int S>
Status closed_form_control(const OrbitConstraintRows<S>& orbit, const AttitudeConstraintRows& att,
                           const UnconstrainedPlant& plant, ControlLawResult* out);

// The simpler form valid when the attitude and unit-norm constraints hold
// (phi3 = phi4 = phi5 = phi5' = 0): Eqs. (65)-(69), accelerations of Eq. (71).
template <int S>
Status closed_form_control_attitude_met(const OrbitConstraintRows<S>& orbit,
                                        const AttitudeConstraintRows& att,
                                        const UnconstrainedPlant& plant, ControlLawResult* out);

// The generic Udwadia-Kalaba force of Eq. (54), Q^C = A^T (A M^-1 A^T)^-1 (b - A a), assembled
// from the full (s+3) x 7 constraint matrix: an independent cross-check of the closed form.
template <int S>
Status generic_control(const OrbitConstraintRows<S>& orbit, const AttitudeConstraintRows& att,
                       const UnconstrainedPlant& plant, Vec<7>* q_control);

// Full A (Eq. 53), b, M^-1 and a (Eq. 29) for the generic form and for tests.
template <int S>
struct FullConstraintSystem {
  Mat<S + 3, 7> A = Mat<S + 3, 7>::Zero();
  Vec<S + 3> b = Vec<S + 3>::Zero();
  Mat<7, 7> M_inv = Mat<7, 7>::Zero();
  Vec<7> a = Vec<7>::Zero();
};
template <int S>
FullConstraintSystem<S> assemble_full_system(const OrbitConstraintRows<S>& orbit,
                                             const AttitudeConstraintRows& att,
                                             const UnconstrainedPlant& plant);

extern template Status closed_form_control<2>(const OrbitConstraintRows<2>&,
                                              const AttitudeConstraintRows&,
                                              const UnconstrainedPlant&, ControlLawResult*);
extern template Status closed_form_control<3>(const OrbitConstraintRows<3>&,
                                              const AttitudeConstraintRows&,
                                              const UnconstrainedPlant&, ControlLawResult*);
extern template Status closed_form_control_attitude_met<2>(const OrbitConstraintRows<2>&,
                                                           const AttitudeConstraintRows&,
                                                           const UnconstrainedPlant&,
                                                           ControlLawResult*);
extern template Status closed_form_control_attitude_met<3>(const OrbitConstraintRows<3>&,
                                                           const AttitudeConstraintRows&,
                                                           const UnconstrainedPlant&,
                                                           ControlLawResult*);
extern template Status generic_control<2>(const OrbitConstraintRows<2>&,
                                          const AttitudeConstraintRows&,
                                          const UnconstrainedPlant&, Vec<7>*);
extern template Status generic_control<3>(const OrbitConstraintRows<3>&,
                                          const AttitudeConstraintRows&,
                                          const UnconstrainedPlant&, Vec<7>*);
extern template FullConstraintSystem<2> assemble_full_system<2>(const OrbitConstraintRows<2>&,
                                                                const AttitudeConstraintRows&,
                                                                const UnconstrainedPlant&);
extern template FullConstraintSystem<3> assemble_full_system<3>(const OrbitConstraintRows<3>&,
                                                                const AttitudeConstraintRows&,
                                                                const UnconstrainedPlant&);

}  // namespace fsw::gnc::fk
