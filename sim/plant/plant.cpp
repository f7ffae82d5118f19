#include "plant/plant.hpp"

#include <algorithm>
#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::sim {

struct Plant::Deriv {
  gnc::Vec3 rd, vd, Xd, Xdd;
  gnc::Vec4 ud;
  gnc::Vec3 wd;
};

gnc::Vec3 misaligned_direction(const gnc::Vec3& d, double a, double b) {
  int k = 0;
  d.cwiseAbs().maxCoeff(&k);
  gnc::Vec3 theta = gnc::Vec3::Zero();
  theta((k + 1) % 3) = a;
  theta((k + 2) % 3) = b;
  const double phi = theta.norm();
  if (phi == 0.0) return d;
  return std::cos(phi) * d + std::sin(phi) * (theta / phi).cross(d);
}

Plant::Plant(const PlantConfig& config, const PlantState& initial) : c_(config), s_(initial) {
  for (std::size_t i = 0; i < interfaces::kNumThrusters; ++i) {
    const auto& g = interfaces::kThrusterLayout[i];
    const gnc::Vec3 d(g.direction[0], g.direction[1], g.direction[2]);
    direction_[i] = misaligned_direction(d, c_.thrust_misalignment_a[i], c_.thrust_misalignment_b[i]);
    misaligned_ = misaligned_ || c_.thrust_misalignment_a[i] != 0.0 || c_.thrust_misalignment_b[i] != 0.0;
  }
}

// The layout's wrench, or with the tilted directions: F = sum T_i d'_i, tau = sum r_i x T_i d'_i.
interfaces::Wrench Plant::delivered_wrench(const std::array<double, interfaces::kNumThrusters>& thrust) const {
  if (!misaligned_) return interfaces::thruster_wrench(thrust);
  gnc::Vec3 f = gnc::Vec3::Zero(), tau = gnc::Vec3::Zero();
  for (std::size_t i = 0; i < interfaces::kNumThrusters; ++i) {
    const auto& p = interfaces::kThrusterLayout[i].position;
    const gnc::Vec3 fi = thrust[i] * direction_[i];
    f += fi;
    tau += gnc::Vec3(p[0], p[1], p[2]).cross(fi);
  }
  return interfaces::Wrench{{f(0), f(1), f(2)}, {tau(0), tau(1), tau(2)}};
}

gnc::Vec4 Plant::quaternion_rate() const { return 0.5 * gnc::quat_E1(s_.u).transpose() * s_.w; }

StepUse Plant::advance(double dt, const std::array<double, interfaces::kNumThrusters>& thrust_in,
                       const ThrusterOverrides& overrides) {
  StepUse use{};
  std::array<double, interfaces::kNumThrusters> thrust{};
  for (std::size_t i = 0; i < thrust.size(); ++i) {
    const double t = std::isfinite(thrust_in[i]) ? thrust_in[i] : 0.0;
    thrust[i] = std::clamp(t, 0.0, c_.max_thrust);
    use.limited = use.limited || thrust[i] != thrust_in[i];
    thrust[i] *= 1.0 + c_.thrust_scale_error[i];  // what the thruster delivers
    use.slot_as_commanded[i] = thrust[i] * dt;
    if (overrides.forced[i]) thrust[i] = overrides.thrust[i];  // stuck, whatever is commanded
    use.slot_impulse[i] = thrust[i] * dt;
    use.impulse += use.slot_impulse[i];
  }
  const interfaces::Wrench w = delivered_wrench(thrust);
  const gnc::Vec3 f_body(w.force[0], w.force[1], w.force[2]);
  const gnc::Vec3 tau(w.torque[0], w.torque[1], w.torque[2]);
  const gnc::Vec3 J = c_.inertia;

  auto deriv = [&](double t, const PlantState& x) {
    Deriv d;
    d.rd = x.leader_v;
    d.vd = gnc::gravity_j2(x.leader_r, c_.earth);
    d.Xd = x.Xd;
    const gnc::Mat3 T = gnc::quat_T(x.u) / x.u.squaredNorm();
    gnc::Vec3 f_eci = T.transpose() * f_body;
    if (c_.disturbance) {  // Eq. (90), force part (the printed vector's torque entries are zero)
      const double fd = c_.disturbance_fd;
      f_eci += gnc::Vec3(fd + 0.1 * fd * std::sin(c_.disturbance_rate * t),
                         fd + 0.1 * fd * std::cos(c_.disturbance_rate * t), fd);
    }
    d.Xdd = gnc::gravity_j2(x.X, c_.earth) + f_eci / c_.mass;
    d.ud = 0.5 * gnc::quat_E1(x.u).transpose() * x.w;
    const gnc::Vec3 Jw = J.cwiseProduct(x.w);
    d.wd = (tau - x.w.cross(Jw)).cwiseQuotient(J);
    return d;
  };
  auto add = [](const PlantState& x, const Deriv& d, double h) {
    PlantState y = x;
    y.leader_r += h * d.rd;
    y.leader_v += h * d.vd;
    y.X += h * d.Xd;
    y.Xd += h * d.Xdd;
    y.u += h * d.ud;
    y.w += h * d.wd;
    return y;
  };

  const int n = std::max(1, c_.substeps);
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const double t = s_.t;
    const Deriv k1 = deriv(t, s_);
    const Deriv k2 = deriv(t + 0.5 * h, add(s_, k1, 0.5 * h));
    const Deriv k3 = deriv(t + 0.5 * h, add(s_, k2, 0.5 * h));
    const Deriv k4 = deriv(t + h, add(s_, k3, h));
    Deriv sum;
    sum.rd = k1.rd + 2 * k2.rd + 2 * k3.rd + k4.rd;
    sum.vd = k1.vd + 2 * k2.vd + 2 * k3.vd + k4.vd;
    sum.Xd = k1.Xd + 2 * k2.Xd + 2 * k3.Xd + k4.Xd;
    sum.Xdd = k1.Xdd + 2 * k2.Xdd + 2 * k3.Xdd + k4.Xdd;
    sum.ud = k1.ud + 2 * k2.ud + 2 * k3.ud + k4.ud;
    sum.wd = k1.wd + 2 * k2.wd + 2 * k3.wd + k4.wd;
    s_ = add(s_, sum, h / 6.0);
    s_.u.normalize();
    s_.t = t + h;
  }
  // Thrust cost: the net force is constant in the body frame over the step.
  const double a = f_body.norm() / c_.mass;
  use.delta_v = a * dt;
  use.energy = a * a * dt;
  return use;
}

TruthErrors truth_errors(const PlantState& s, double rho0, const gnc::GravityModel& earth) {
  const gnc::HillFrame hf = gnc::hill_frame(gnc::leader_kinematics_j2(s.leader_r, s.leader_v, earth));
  TruthErrors e{};
  const gnc::Vec3 RX = hf.R * s.X;
  e.e1 = std::sqrt(RX(1) * RX(1) + RX(2) * RX(2)) - rho0;
  e.e2 = 2.0 * (RX(0) - hf.rL) - RX(2);
  const gnc::Vec3 xi = gnc::quat_T(s.u) * (s.leader_r - s.X);
  // atan2 keeps full precision for the small angles of interest (acos does not).
  e.e3_deg = std::atan2(std::hypot(xi(0), xi(1)), xi(2)) * 180.0 / M_PI;
  e.e4 = s.u.squaredNorm() - 1.0;
  return e;
}

}  // namespace fsw::sim
