// A smooth change of a commanded parameter (the PCO radius, the pointing-target offset): a
// quintic from the current value, rate and acceleration to the goal at rest, so value, rate and
// acceleration are continuous and the law can be fed the exact rates (orbit_constraints.hpp).
// Its duration T is the shortest (starting from 1.875 |D| / max_rate, the rest-to-rest optimum,
// grown by 25 % at most 40 times) whose peak rate, sampled at 64 points, stays within max_rate.
// No heap; fixed-size Eigen; every loop bounded.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace fsw::executive {

template <int N>
class SmoothProfile {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  struct Sample {
    Vector value = Vector::Zero();
    Vector rate = Vector::Zero();
    Vector accel = Vector::Zero();
  };

  void reset(const Vector& value) {
    p0_ = value;
    goal_ = value;
    v0_.setZero();
    a0_.setZero();
    c3_.setZero();
    c4_.setZero();
    c5_.setZero();
    duration_ = 0.0;
    elapsed_ = 0.0;
  }

  // Starts a change to goal from where the profile is now. max_rate <= 0: a step.
  void command(const Vector& goal, double max_rate) {
    const Sample now = at(elapsed_);
    p0_ = now.value;
    v0_ = now.rate;
    a0_ = now.accel;
    goal_ = goal;
    elapsed_ = 0.0;
    if (!(max_rate > 0.0)) {
      p0_ = goal;
      v0_.setZero();
      a0_.setZero();
      duration_ = 0.0;
      return;
    }
    const double distance = (goal - p0_).norm();
    double T = 1.875 * distance / max_rate;
    if (T < 1.0) {
      T = 1.0;
    }
    for (int grow = 0; grow < 40; ++grow) {
      set_coefficients(T);
      if (peak_rate() <= max_rate * (1.0 + 1e-9)) {
        break;
      }
      T *= 1.25;
    }
  }

  // The profile tau seconds after the current time (tau >= 0), without moving it.
  Sample ahead(double tau) const { return at(elapsed_ + tau); }
  void advance(double dt) { elapsed_ += dt; }

  bool active() const { return elapsed_ < duration_; }
  const Vector& goal() const { return goal_; }
  double duration() const { return duration_; }

 private:
  void set_coefficients(double T) {
    duration_ = T;
    const Vector D = goal_ - p0_;
    const double T2 = T * T;
    c3_ = (20.0 * D - 12.0 * v0_ * T - 3.0 * a0_ * T2) / (2.0 * T2 * T);
    c4_ = (-30.0 * D + 16.0 * v0_ * T + 3.0 * a0_ * T2) / (2.0 * T2 * T2);
    c5_ = (12.0 * D - 6.0 * v0_ * T - a0_ * T2) / (2.0 * T2 * T2 * T);
  }

  double peak_rate() const {
    double peak = 0.0;
    for (int k = 0; k <= 64; ++k) {
      const double r = at(duration_ * static_cast<double>(k) / 64.0).rate.norm();
      peak = r > peak ? r : peak;
    }
    return peak;
  }

  Sample at(double t) const {
    Sample s;
    if (!(t < duration_)) {
      s.value = goal_;
      return s;
    }
    const double t2 = t * t;
    const double t3 = t2 * t;
    s.value = p0_ + v0_ * t + 0.5 * a0_ * t2 + c3_ * t3 + c4_ * t3 * t + c5_ * t3 * t2;
    s.rate = v0_ + a0_ * t + 3.0 * c3_ * t2 + 4.0 * c4_ * t3 + 5.0 * c5_ * t2 * t2;
    s.accel = a0_ + 6.0 * c3_ * t + 12.0 * c4_ * t2 + 20.0 * c5_ * t3;
    return s;
  }

  Vector p0_ = Vector::Zero();
  Vector goal_ = Vector::Zero();
  Vector v0_ = Vector::Zero();
  Vector a0_ = Vector::Zero();
  Vector c3_ = Vector::Zero();
  Vector c4_ = Vector::Zero();
  Vector c5_ = Vector::Zero();
  double duration_ = 0.0;
  double elapsed_ = 0.0;
};

}  // namespace fsw::executive
