#include "reconfig_reference/navigation.hpp"

#include <Eigen/LU>

#include "gnc/reconfiguration/hcw.hpp"

namespace reconfig_sim {

namespace rc = fsw::gnc::reconfiguration;
using fsw::gnc::Mat4;
using fsw::gnc::Vec2;
using fsw::gnc::Vec4;

namespace {
// Physical-state STM of Eq. (6): Phi_phys = S^-1 Phi S with S the Omega scaling.
Mat4 physical_stm(double w, double h) {
  Mat4 s = Mat4::Zero();  // scaled = s * physical, physical order [x, y, xd, yd]
  s(0, 0) = w;
  s(1, 2) = 1.0;
  s(2, 1) = w;
  s(3, 3) = 1.0;
  return s.inverse() * rc::hcw_stm(w, h) * s;
}
}  // namespace

void RelativeNavFilter::init(const NavConfig& cfg, const Vec4& z) {
  cfg_ = cfg;
  x_ = z;
  p_ = Mat4::Zero();
  p_(0, 0) = p_(1, 1) = cfg.sigma_pos * cfg.sigma_pos;
  p_(2, 2) = p_(3, 3) = cfg.sigma_vel * cfg.sigma_vel;
}

void RelativeNavFilter::step(double h, const Vec2& u, const Vec4& z) {
  const Mat4 f = physical_stm(cfg_.omega, h);
  // Input over the step (zero-order hold), to second order in h: B h + A B h^2 / 2.
  const double w = cfg_.omega;
  const Vec4 bu(0.5 * h * h * u(0), 0.5 * h * h * u(1), h * u(0) + w * h * h * u(1),
                h * u(1) - w * h * h * u(0));
  x_ = f * x_ + bu;
  Mat4 q = Mat4::Zero();
  const double qa = cfg_.sigma_acc * cfg_.sigma_acc * h;  // velocity random walk
  q(0, 0) = q(1, 1) = qa * h * h / 3.0;
  q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = qa * h / 2.0;
  q(2, 2) = q(3, 3) = qa;
  p_ = f * p_ * f.transpose() + q;
  Mat4 r = Mat4::Zero();
  r(0, 0) = r(1, 1) = cfg_.sigma_pos * cfg_.sigma_pos;
  r(2, 2) = r(3, 3) = cfg_.sigma_vel * cfg_.sigma_vel;
  const Mat4 k = p_ * (p_ + r).inverse();  // H = I
  x_ += k * (z - x_);
  p_ = (Mat4::Identity() - k) * p_;
  p_ = 0.5 * (p_ + p_.transpose());
}

}  // namespace reconfig_sim
