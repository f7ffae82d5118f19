// Shared set-up of the Section 4 problem for the reconfiguration tests.
#pragma once

#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "reconfiguration/paper_numbers.hpp"
#include "reconfig_reference/simulation.hpp"

namespace reconfig_test {

inline fsw::gnc::reconfiguration::ReconfigurationProblem paper_problem(double psi_offset_deg) {
  fsw::gnc::reconfiguration::ReconfigurationProblem pr;
  pr.omega = reconfig_sim::kOmega;
  pr.x_initial = fsw::gnc::reconfiguration::to_scaled(reconfig_sim::initial_physical_state(),
                                                      reconfig_sim::kOmega);
  pr.a_final = reconfig_sim::kAf;
  pr.psi_offset = reconfig_sim::deg2rad(psi_offset_deg);
  return pr;
}

inline reconfig_sim::SimConfig paper_sim(const reconfig_sim::PaperCase& pc) {
  reconfig_sim::SimConfig c;
  c.omega = reconfig_sim::kOmega;
  c.initial_state = reconfig_sim::initial_physical_state();
  c.a_final = reconfig_sim::kAf;
  c.psi_offset = reconfig_sim::deg2rad(pc.psi_offset_deg);
  c.t0 = pc.t0;
  c.tf = pc.tf;
  c.dt = 0.1;
  c.vehicle = {reconfig_sim::kMass, reconfig_sim::kJz, reconfig_sim::kBeta1, reconfig_sim::kBeta2};
  c.leader_radius = reconfig_sim::leader_radius();
  c.mu = fsw::gnc::earth::kGM;
  return c;
}

}  // namespace reconfig_test
