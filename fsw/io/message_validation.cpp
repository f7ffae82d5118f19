#include "io/message_validation.hpp"

#include <cmath>

namespace fsw::io {
namespace {

template <std::size_t N>
bool finite(const double (&v)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!std::isfinite(v[i])) {
      return false;
    }
  }
  return true;
}

template <std::size_t N>
double norm(const double (&v)[N]) {
  double s = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    s += v[i] * v[i];
  }
  return std::sqrt(s);
}

}  // namespace

const char* to_string(SensorCheck c) {
  switch (c) {
    case SensorCheck::kOk: return "ok";
    case SensorCheck::kNotFinite: return "not finite";
    case SensorCheck::kStaleStep: return "stale step";
    case SensorCheck::kBadPeriod: return "bad period";
    case SensorCheck::kTimeMismatch: return "time mismatch";
    case SensorCheck::kQuaternionNorm: return "quaternion norm";
    case SensorCheck::kOutOfRange: return "out of range";
    case SensorCheck::kSeparation: return "separation";
    case SensorCheck::kStepJump: return "step jump";
    case SensorCheck::kJumpWhileLive: return "jump while live";
    case SensorCheck::kCount: break;
  }
  return "unknown";
}

SensorCheck validate_sensor(const formation_sensor_t& m, const SensorLimits& lim,
                            std::int64_t last_step) {
  if (!std::isfinite(m.t) || !std::isfinite(m.dt) || !finite(m.leader_r) || !finite(m.leader_v) ||
      !finite(m.X) || !finite(m.Xd) || !finite(m.u) || !finite(m.ud)) {
    return SensorCheck::kNotFinite;
  }
  if (m.step < 0 || m.step <= last_step) {
    return SensorCheck::kStaleStep;
  }
  // last_step >= 0 here bounds the subtraction (m.step > last_step >= 0: no overflow).
  if (last_step >= 0 && m.step - last_step > lim.max_step_gap) {
    return SensorCheck::kStepJump;
  }
  if (!(m.dt >= lim.min_dt && m.dt <= lim.max_dt)) {
    return SensorCheck::kBadPeriod;
  }
  if (std::fabs(m.t - static_cast<double>(m.step) * m.dt) > lim.time_tolerance * (1.0 + std::fabs(m.t))) {
    return SensorCheck::kTimeMismatch;
  }
  const double qn = m.u[0] * m.u[0] + m.u[1] * m.u[1] + m.u[2] * m.u[2] + m.u[3] * m.u[3];
  if (std::fabs(qn - 1.0) > lim.quaternion_norm_tolerance) {
    return SensorCheck::kQuaternionNorm;
  }
  const double rl = norm(m.leader_r);
  const double rf = norm(m.X);
  if (rl < lim.min_radius || rl > lim.max_radius || rf < lim.min_radius || rf > lim.max_radius ||
      norm(m.leader_v) > lim.max_speed || norm(m.Xd) > lim.max_speed ||
      norm(m.ud) > lim.max_quaternion_rate) {
    return SensorCheck::kOutOfRange;
  }
  const double dx = m.X[0] - m.leader_r[0];
  const double dy = m.X[1] - m.leader_r[1];
  const double dz = m.X[2] - m.leader_r[2];
  if (std::sqrt(dx * dx + dy * dy + dz * dz) > lim.max_separation) {
    return SensorCheck::kSeparation;
  }
  return SensorCheck::kOk;
}

}  // namespace fsw::io
