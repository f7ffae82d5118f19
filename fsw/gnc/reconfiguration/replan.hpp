// Re-planning a two-thruster reconfiguration (Yoshimura 2018) from the measured state, for the
// "start reconfiguration (size, duration)" telecommand. The paper plans from a state given at
// t = 0 (theta = Omega t = 0) and picks the manoeuvre window (t0, tf) so that the planned thrust
// direction at t0 is the spacecraft's inertially held attitude (Eqs. 75-77). Here:
//   1. the measured in-plane state (leader Hill frame from the ECI packet) is taken back along
//      the free HCW motion to a plan epoch tau = 0 at t = k P (P = 2 pi/Omega), Eq. (5) inverted:
//      x(0) = Phi(-tau_c) x(tau_c). Epochs are whole orbits so theta = Omega tau keeps its meaning;
//   2. the attitude held since the command gives the Eq. (36) offset: an inertially fixed body
//      has psi(tau) = psi_c - Omega (tau - tau_c), and Eq. (77) (Psi(t0) = 0) is
//      wrap(psi_d(t0) + Omega t0 + psi_offset) = 0, so psi_offset = -(psi_c + Omega tau_c);
//   3. every Eq. (77) root (t0 from Eq. 76) for epochs k and k + 1 that starts at least `lead`
//      seconds after the command and ends within `duration` of that earliest start is a
//      candidate; the one ending last (the longest such manoeuvre, hence the least energy) is
//      planned (plan_for_times). The window (t0, tf) is the attitude constraint's to choose
//      (Sec. 3.4), so the duration is an upper bound, not an exact length. The paper's own
//      window is found this way.
// Bounded work (two scans of kEndTimeScanSamples plus bisections), no heap.
#pragma once

#include "gnc/common/measurement.hpp"
#include "gnc/common/status.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace fsw::gnc::reconfiguration {

struct ReplanRequest {
  double size_m = 0.0;      // target relative-orbit size a_f (Eq. 11)
  double duration_s = 0.0;  // the manoeuvre must end within this long after the earliest start
  double lead_s = 10.0;     // earliest start after the command
};

struct ReplanResult {
  MinEnergyPlan plan{};                // times on the plan clock tau = t - epoch
  double epoch = 0.0;                  // s, mission time of tau = 0 (a whole number of orbits)
  double psi_offset = 0.0;             // rad, Eq. (36)
  Vec4 state_at_epoch = Vec4::Zero();  // physical [x, y, xdot, ydot] at tau = 0
};

// omega: the planned leader rate Omega, rad/s.
// kInvalidInput: not planar / leader rate off Omega / bad request;
// kNoSolution: no Eq. (77) root starts after the lead.
Status replan_reconfiguration(double omega, const Measurement& m, const ReplanRequest& request,
                              ReplanResult* out);

}  // namespace fsw::gnc::reconfiguration
