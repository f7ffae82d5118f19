// Thruster allocation for the 12-thruster layout of fsw/interfaces/thruster_layout.hpp.
//
// Each group of four thrusters (a: +dir/+arm, b: +dir/-arm, c: -dir/+arm, e: -dir/-arm) must give
// the group's force F along its axis and torque tau about its torque axis (r x F of the layout):
//     F = a + b - c - e,     tau / arm = -a + b + c - e
// a and c sit at the same point and fire in opposite directions, as do b and e, so
// p = a - c = (F - tau/arm) / 2 and q = b - e = (F + tau/arm) / 2. The non-negative,
// minimum-total-thrust solution fires only one thruster of each opposing pair:
//     a = max(p, 0), c = max(-p, 0), b = max(q, 0), e = max(-q, 0).
// This is exact and closed form (no iteration needed, so the "iteration limit" is zero loops).
// If any thrust exceeds the limit, all twelve are scaled by the same factor, which keeps the
// direction of the 6-D wrench and reports the saturation.
#pragma once

#include <array>
#include <cstdint>

#include "gnc/common/types.hpp"
#include "interfaces/thruster_layout.hpp"

namespace fsw::executive {

enum class AllocationStatus : std::uint8_t { kOk = 0, kSaturated, kInvalidInput };

struct AllocationResult {
  AllocationStatus status = AllocationStatus::kOk;
  std::array<double, interfaces::kNumThrusters> thrust{};  // N, each in [0, max_thrust]
  double scale = 1.0;            // factor applied on saturation (1 if none)
};

// force_body in N, torque_body in N m; max_thrust > 0. Invalid input gives all thrusters off.
AllocationResult allocate(const gnc::Vec3& force_body, const gnc::Vec3& torque_body,
                          double max_thrust);

}  // namespace fsw::executive
