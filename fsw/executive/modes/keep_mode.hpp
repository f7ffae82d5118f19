// KEEP: formation keeping (Cho & Udwadia 2013) with the sample-and-hold midpoint evaluation
// (gnc/formation_keeping/hold_predictor.hpp), the optional PD add-on of Eq. (89)
// (gnc/formation_keeping/pd_reference.hpp) and the smooth profiles of the telecommanded
// parameters (rho0, pointing-target offset; see GncConfig). On entering KEEP the PD reference
// is set to the measured follower state; every cycle its force K_D e' + K_P e is added to the
// law's force. The law's output is a body force and torque for the 12-thruster allocation.
#pragma once

#include "executive/gnc_config.hpp"
#include "executive/modes/mode_law.hpp"
#include "executive/parameter_profile.hpp"
#include "gnc/formation_keeping/hold_predictor.hpp"
#include "gnc/formation_keeping/pd_reference.hpp"

namespace fsw::executive {

class KeepMode final : public ModeLaw {
 public:
  // The law reads and the setters change config->fk (the configuration the cycle reports).
  void init(GncConfig* config);
  void enter() noexcept override;
  LawOutcome step(const gnc::Measurement& m, CycleOutput& out, GncCounters& counters,
                  ModeCommand& cmd) noexcept override;

  // Telecommanded parameters; these refuse only values the law cannot use (non-finite,
  // non-positive). latest: the latest accepted measurement (nullptr before the first).
  bool set_rho0(double rho0_m, const gnc::Measurement* latest);
  bool set_gains(double alpha, double beta);
  bool set_target_offset(const gnc::Vec3& offset_eci);

  double rho0_commanded() const { return rho0_profile_.goal()(0); }
  bool rho0_changing() const { return rho0_profile_.active(); }
  const gnc::Vec3& target_offset_commanded() const { return target_profile_.goal(); }

 private:
  void sample_parameters(double h);  // profiles at t + h into the law's inputs
  void advance_parameters(double dt);
  bool evaluate(const gnc::Measurement& m, double h, CycleOutput& out, GncCounters& counters);
  // Eq. (89): the PD force for this cycle (zero if off); the reference advanced by m.dt.
  gnc::Vec3 pd_step(const gnc::Measurement& m, double h, CycleOutput& out, GncCounters& counters);

  GncConfig* config_ = nullptr;
  gnc::fk::HeldCommand held_{};
  bool pd_active_ = false;
  gnc::fk::PdReference pd_ref_{};
  gnc::fk::ControlOutput pd_scratch_{};
  SmoothProfile<1> rho0_profile_{};
  bool phase_hold_ = false;  // a rho0 change is being flown on the three-axis constraint
  SmoothProfile<3> target_profile_{};
  gnc::fk::TargetOffset target_{};  // offset, rate, acceleration used this cycle
};

}  // namespace fsw::executive
