// Thruster layout of the follower (body frame, principal axes, origin at the centre of mass).
// Twelve throttleable thrusters in three groups of four. Group k fires along +/- body axis k
// from two points offset by +/- arm along the next axis, so that each group produces force along
// its axis and torque about the third one:
//   group x (0-3): offset along y, torque about z
//   group y (4-7): offset along z, torque about x
//   group z (8-11): offset along x, torque about y
// Within a group the order is: (+dir, +offset), (+dir, -offset), (-dir, +offset), (-dir, -offset).
// Thruster i is carried by CAN message THR_CMD_(i/2), signal A if i is even, B if odd.
#pragma once

#include <array>
#include <cstddef>

#include "interfaces/can_bus.hpp"

namespace fsw::interfaces {

inline constexpr std::size_t kNumThrusters = can::kNumThrusters;
inline constexpr double kThrusterArmM = 0.15;     // m, moment arm of every thruster

// The two-thruster vehicle of the reconfiguration law (Yoshimura 2018, Eq. 35) uses the two
// +x_b thrusters of group x: f1 at -y_b (positive torque about z), f2 at +y_b.
inline constexpr std::size_t kReconfigSlotF1 = 1;  // THR_CMD_0 signal B
inline constexpr std::size_t kReconfigSlotF2 = 0;  // THR_CMD_0 signal A

struct ThrusterGeometry {
  std::array<double, 3> position;   // m, body frame
  std::array<double, 3> direction;  // unit vector of the force on the spacecraft, body frame
};

inline constexpr double kA = kThrusterArmM;
inline constexpr std::array<ThrusterGeometry, kNumThrusters> kThrusterLayout{{
    {{0.0, kA, 0.0}, {1.0, 0.0, 0.0}},  {{0.0, -kA, 0.0}, {1.0, 0.0, 0.0}},
    {{0.0, kA, 0.0}, {-1.0, 0.0, 0.0}}, {{0.0, -kA, 0.0}, {-1.0, 0.0, 0.0}},
    {{0.0, 0.0, kA}, {0.0, 1.0, 0.0}},  {{0.0, 0.0, -kA}, {0.0, 1.0, 0.0}},
    {{0.0, 0.0, kA}, {0.0, -1.0, 0.0}}, {{0.0, 0.0, -kA}, {0.0, -1.0, 0.0}},
    {{kA, 0.0, 0.0}, {0.0, 0.0, 1.0}},  {{-kA, 0.0, 0.0}, {0.0, 0.0, 1.0}},
    {{kA, 0.0, 0.0}, {0.0, 0.0, -1.0}}, {{-kA, 0.0, 0.0}, {0.0, 0.0, -1.0}},
}};

// Force (body, N) and torque (body, N m) produced by a set of thrusts (N), computed from the
// layout table (r x F summed), independently of any allocation algorithm.
struct Wrench {
  std::array<double, 3> force{};
  std::array<double, 3> torque{};
};

constexpr Wrench thruster_wrench(const std::array<double, kNumThrusters>& thrust) {
  Wrench w{};
  for (std::size_t i = 0; i < kNumThrusters; ++i) {
    const auto& g = kThrusterLayout[i];
    const double f0 = g.direction[0] * thrust[i];
    const double f1 = g.direction[1] * thrust[i];
    const double f2 = g.direction[2] * thrust[i];
    w.force[0] += f0;
    w.force[1] += f1;
    w.force[2] += f2;
    w.torque[0] += g.position[1] * f2 - g.position[2] * f1;
    w.torque[1] += g.position[2] * f0 - g.position[0] * f2;
    w.torque[2] += g.position[0] * f1 - g.position[1] * f0;
  }
  return w;
}

}  // namespace fsw::interfaces
