// Reference propagation of the PD add-on (Cho & Udwadia 2013, Eq. 89):
//   M q'' = Q + Q^C + (Q~ + K_D e' + K_P e),  e = q_ref - q,
// q_ref the undisturbed controlled trajectory of Eq. (70) from the state at KEEP entry. Every
// cycle the force K_D e' + K_P e (translation, ECI, pd_addon_force) is formed and the reference
// is advanced over the step by one classical RK4 step (4 law evaluations at the reference
// state, the leader propagated alongside from its measured state with J2 gravity). The
// reference is kept relative to the leader (X_ref - r_L, Xd_ref - v_L), so the error is formed
// without the rounding of 7e6 m positions. With a midpoint hold (h > 0) the error is taken at
// the step's midpoint (e + h e', e' + h (a_ref - a)) like the law itself: a force computed at t
// and held over the step would lag by dt/2, i.e. add -K_P dt/2 = -0.025 kg/s of damping, more
// than the paper's K_D = 0.02 kg/s.
#pragma once

#include "gnc/common/measurement.hpp"
#include "gnc/common/status.hpp"
#include "gnc/formation_keeping/formation_keeping.hpp"
#include "gnc/formation_keeping/hold_predictor.hpp"
#include "gnc/formation_keeping/pd_addon.hpp"

namespace fsw::gnc::fk {

struct PdReference {                // the reference, relative to the leader
  Vec3 d = Vec3::Zero();            // X_ref - r_L, m
  Vec3 dd = Vec3::Zero();           // Xd_ref - v_L, m/s
  Vec4 u = Vec4(1, 0, 0, 0);
  Vec4 ud = Vec4::Zero();
};

// The reference at the measured follower state (KEEP entry or a reset).
PdReference pd_reference_at(const Measurement& m);

struct PdResult {
  Vec3 error = Vec3::Zero();       // X_ref - X at the measurement's t, m (ECI)
  Vec3 error_rate = Vec3::Zero();  // Xd_ref - Xd, m/s
  Vec3 force = Vec3::Zero();       // K_D e' + K_P e, N (zero on failure)
};

// The PD force for this cycle and the reference advanced by m.dt. h: the hold offset (midpoint
// hold: dt/2), held: the previous command (for the follower's predicted acceleration). If the
// law fails at the reference, returns its status, leaves *ref unchanged and the force zero (the
// error is still filled). scratch: the law's output buffer (kept off the stack by the caller).
Status pd_reference_step(const FormationKeepingConfig& fk, const PdGains& gains, const TargetOffset& target,
                         const Measurement& m, double h, const HeldCommand& held, PdReference* ref,
                         PdResult* out, ControlOutput* scratch);

}  // namespace fsw::gnc::fk
