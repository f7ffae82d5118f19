#include "app/fleet_setup.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/orbit/hill_frame.hpp"

namespace fsw::sim {
namespace {

// The quaternion u (scalar first) whose quat_T (ECI -> body) is T.
gnc::Vec4 quaternion_of(const gnc::Mat3& T) {
  const Eigen::Quaterniond q(T);
  const gnc::Vec4 a(q.w(), q.x(), q.y(), q.z());
  const gnc::Vec4 b(q.w(), -q.x(), -q.y(), -q.z());
  return (gnc::quat_T(a) - T).norm() < (gnc::quat_T(b) - T).norm() ? a : b;
}

// Attitude with body z on the line of sight to the leader's centre (Eq. 88's target), body x and
// y turned from Eq. 88's by the smallest rotation, and the body rate that keeps z on the line of
// sight at t = 0 (omega = l x l' / |l|^2).
void point_at_leader(const Cho2013Scenario& paper, PlantState* s) {
  const gnc::Vec3 l = s->leader_r - s->X, ld = s->leader_v - s->Xd;
  const gnc::Mat3 T0 = gnc::quat_T(paper.u0.normalized());
  const gnc::Vec3 z0 = T0.transpose() * gnc::Vec3::UnitZ();
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(z0, l.normalized());
  const gnc::Mat3 T = T0 * turn.toRotationMatrix().transpose();  // body axes turned with z
  s->u = quaternion_of(T);
  s->w = gnc::quat_T(s->u) * (l.cross(ld) / l.squaredNorm());
}

}  // namespace

std::uint64_t follower_seed(std::uint64_t seed, int id) {
  if (id == 1) return seed;
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(id)};
  std::array<std::uint32_t, 2> words{};
  seq.generate(words.begin(), words.end());
  return (static_cast<std::uint64_t>(words[0]) << 32) | words[1];
}

void pco_hill_state(double rho, double phi, double n, gnc::Vec3* x, gnc::Vec3* xd) {
  const double c = std::cos(phi), s = std::sin(phi);
  *x = gnc::Vec3(0.5 * rho * s, rho * c, rho * s);
  *xd = gnc::Vec3(0.5 * rho * n * c, -rho * n * s, rho * n * c);
}

PlantState follower_initial_state(const Cho2013Scenario& paper, const config::FleetTable& fleet, int k) {
  const InitialConditions ic = initial_conditions(paper);
  const double rho = fleet.rho0_of(k, paper.rho0);
  const double phi = fleet.phase_of(k);
  const bool explicit_state = fleet.placement == config::Placement::kExplicit;
  if (!explicit_state && phi == 0.0 && rho == paper.rho0) return plant_state(ic);  // the paper's follower
  gnc::Vec3 x, xd;
  if (explicit_state) {
    const auto& h = fleet.hill_states[static_cast<std::size_t>(k - 1)];
    x = gnc::Vec3(h[0], h[1], h[2]);
    xd = gnc::Vec3(h[3], h[4], h[5]);
  } else {
    pco_hill_state(rho, phi, paper.mean_motion(), &x, &xd);
    x += paper.position_error_hill;
    xd += paper.velocity_error_hill;
  }
  PlantState s = plant_state(ic);
  const gnc::HillFrame hill = gnc::hill_frame(gnc::leader_kinematics_j2(ic.leader_r, ic.leader_v, paper.earth));
  gnc::hill_to_eci(hill, x, xd, &s.X, &s.Xd);
  point_at_leader(paper, &s);
  return s;
}

}  // namespace fsw::sim
