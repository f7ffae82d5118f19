// Relative navigation for the re-planning study: a linear Kalman filter on the HCW model
// (Eq. 3) fed with noisy full-state measurements (position and velocity) and the commanded
// acceleration. Unmodelled nonlinear gravity (Eqs. 1-2) is covered by an acceleration
// process noise. Simulation-side only (the flight library receives the estimate).
#pragma once

#include "gnc/common/types.hpp"

namespace reconfig_sim {

struct NavConfig {
  double omega = 0.0;
  double sigma_pos = 0.03;    // m, measurement 1-sigma per axis
  double sigma_vel = 0.0025;  // m/s, measurement 1-sigma per axis
  double sigma_acc = 2e-6;    // m/s^2, process noise (unmodelled acceleration)
};

class RelativeNavFilter {
 public:
  void init(const NavConfig& cfg, const fsw::gnc::Vec4& first_measurement);
  // Propagates over h with constant applied acceleration u, then updates with z (physical
  // state measurement [x, y, xdot, ydot]).
  void step(double h, const fsw::gnc::Vec2& u, const fsw::gnc::Vec4& z);
  const fsw::gnc::Vec4& estimate() const { return x_; }

 private:
  NavConfig cfg_{};
  fsw::gnc::Vec4 x_ = fsw::gnc::Vec4::Zero();
  fsw::gnc::Mat4 p_ = fsw::gnc::Mat4::Identity();
};

}  // namespace reconfig_sim
