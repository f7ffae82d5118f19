// Two-body + J2 gravity (Cho & Udwadia 2013, Eq. 15) and its exact gradient, which gives the
// leader's jerk j = (da/dr) v without finite differences.
#pragma once

#include "gnc/common/earth.hpp"
#include "gnc/common/types.hpp"

namespace fsw::gnc {

struct GravityModel {
  double gm = earth::kGM;
  double radius = earth::kRadius;
  double j2 = earth::kJ2;
};

// Eq. (15): a = -GM r / |r|^3 + a_J2. Caller guarantees |r| > 0 (validated upstream).
Vec3 gravity_j2(const Vec3& r, const GravityModel& model = GravityModel{});

// d a / d r of Eq. (15) (symmetric 3x3), derived by hand and checked against a complex-step
// derivative in tests/unit/test_earth_gravity.cpp.
Mat3 gravity_j2_gradient(const Vec3& r, const GravityModel& model = GravityModel{});

}  // namespace fsw::gnc
