// RECONFIG (Yoshimura 2018, two thrusters along +x_b, fsw/gnc/reconfiguration/): the
// minimum-energy plan (Eqs. 56-57, boundary conditions of Eqs. 61-73) is computed once at init
// from the scenario, or re-planned from the measured state by telecommand
// (gnc/reconfiguration/replan.hpp). Each cycle takes psi (angle of x_b in the leader's Hill
// frame, from the ECI quaternion and the leader's r, v) and psi_dot = omega_z - Omega_L, and
// runs controller_step() at the packet's t (the same sampling as the reference run, which holds
// the thrusts from t). f1 goes to thruster slot kReconfigSlotF1 (THR_CMD_0 signal B, +x_b at
// -y_b: positive torque about z), f2 to kReconfigSlotF2 (THR_CMD_0 signal A, +x_b at +y_b); the
// other ten thrusters are commanded zero. Above max_thrust both thrusts are scaled by one
// factor. Outside [t0, tf) the command is zero; at t >= tf the manoeuvre is complete. The
// attitude must be planar (body z within 1 deg of the orbit normal) and the measured leader
// rate within 1 % of the planned Omega, else the cycle counts as a law failure.
#pragma once

#include "executive/gnc_config.hpp"
#include "executive/modes/mode_law.hpp"
#include "gnc/reconfiguration/min_energy.hpp"

namespace fsw::executive {

class ReconfigMode final : public ModeLaw {
 public:
  // Plans the scenario's manoeuvre if config->enabled. Returns false if a configured plan
  // cannot be computed (and for an unconfigured vehicle).
  bool init(const ReconfigConfig* config);
  LawOutcome step(const gnc::Measurement& m, CycleOutput& out, GncCounters& counters,
                  ModeCommand& cmd) noexcept override;

  // A new plan to a relative orbit of size_m ending within duration_s of the earliest start,
  // the thrusters starting no earlier than lead_s after m. Leaves the plan as it was on failure.
  gnc::Status replan(const gnc::Measurement& m, double size_m, double duration_s, double lead_s);

  const gnc::reconfiguration::MinEnergyPlan& plan() const { return plan_; }
  double plan_epoch() const { return plan_epoch_; }  // mission time of the plan clock's zero

 private:
  double scale_to_limit(double* f1, double* f2, GncCounters& counters) const;

  const ReconfigConfig* config_ = nullptr;
  gnc::reconfiguration::MinEnergyPlan plan_{};
  double plan_epoch_ = 0.0;
};

}  // namespace fsw::executive
