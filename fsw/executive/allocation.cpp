#include "executive/allocation.hpp"

#include <algorithm>
#include <cmath>

#include "gnc/common/finite.hpp"

namespace fsw::executive {

AllocationResult allocate(const gnc::Vec3& force_body, const gnc::Vec3& torque_body,
                          double max_thrust) {
  AllocationResult r{};
  if (!gnc::all_finite(force_body) || !gnc::all_finite(torque_body) || !std::isfinite(max_thrust) ||
      max_thrust <= 0.0) {
    r.status = AllocationStatus::kInvalidInput;
    return r;
  }
  constexpr double arm = interfaces::kThrusterArmM;
  // Group g: force axis g, torque axis (g + 2) % 3 (x-group -> z, y-group -> x, z-group -> y).
  for (int g = 0; g < 3; ++g) {
    const double f = force_body(g);
    const double tau = torque_body((g + 2) % 3);
    const double p = 0.5 * (f - tau / arm);
    const double q = 0.5 * (f + tau / arm);
    const auto base = static_cast<std::size_t>(4 * g);
    r.thrust[base + 0] = std::max(p, 0.0);   // a: +dir, +arm
    r.thrust[base + 1] = std::max(q, 0.0);   // b: +dir, -arm
    r.thrust[base + 2] = std::max(-p, 0.0);  // c: -dir, +arm
    r.thrust[base + 3] = std::max(-q, 0.0);  // e: -dir, -arm
  }
  double peak = 0.0;
  for (double t : r.thrust) {
    peak = std::max(peak, t);
  }
  if (peak > max_thrust) {
    r.scale = max_thrust / peak;
    for (double& t : r.thrust) {
      t = std::min(t * r.scale, max_thrust);
    }
    r.status = AllocationStatus::kSaturated;
  }
  return r;
}

}  // namespace fsw::executive
