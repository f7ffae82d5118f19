#include "app/fault_injector.hpp"

#include <string>

#include "gnc/orbit/hill_frame.hpp"

namespace fsw::sim {
namespace {

using config::FaultKind;

std::string describe(const config::FaultEntry& e) {
  std::string s(config::fault_kind_name(e.kind));
  if (e.is_thruster()) s += " slot " + std::to_string(e.slot);
  return s;
}

}  // namespace

FollowerFaults::FollowerFaults(int id, const std::vector<config::FaultEntry>& all, double max_thrust)
    : id_(id), max_thrust_(max_thrust) {
  for (const auto& e : all) {
    if (e.follower == id) faults_.push_back(Fault{e});
  }
}

void FollowerFaults::event(const Fault& f, bool on, double t, std::FILE* log) const {
  if (log == nullptr) return;
  std::fprintf(log, "sim: follower %d: fault %s %s at t = %.3f s\n", id_, describe(f.entry).c_str(),
               on ? "active" : "ended", t);
}

void FollowerFaults::begin_step(double t, std::FILE* log) {
  dropped_ = false;
  bias_.setZero();
  stuck_ = ThrusterOverrides{};
  for (Fault& f : faults_) {
    const bool on = f.entry.active_at(t);
    if (on && !f.on) {
      f.from_s = f.ever ? f.from_s : t;
      f.ever = true;
      event(f, true, t, log);
    } else if (!on && f.on) {
      f.to_s = t;
      event(f, false, t, log);
    }
    f.on = on;
    if (!on) continue;
    const auto slot = static_cast<std::size_t>(f.entry.slot);
    switch (f.entry.kind) {
      case FaultKind::kThrusterStuckOff:
      case FaultKind::kThrusterStuckOn:
        stuck_.forced[slot] = true;
        stuck_.thrust[slot] = f.entry.kind == FaultKind::kThrusterStuckOn ? f.entry.level * max_thrust_ : 0.0;
        break;
      case FaultKind::kSensorDropout:
        dropped_ = true;
        break;
      case FaultKind::kSensorBias:
        bias_ = gnc::Vec3(f.entry.position_m[0], f.entry.position_m[1], f.entry.position_m[2]);
        break;
    }
  }
}

void FollowerFaults::finish(double t, std::FILE* log) {
  for (Fault& f : faults_) {
    if (!f.on) continue;
    f.on = false;
    f.to_s = t;
    event(f, false, t, log);
  }
}

void FollowerFaults::count_dropped() {
  for (Fault& f : faults_) {
    if (f.on && f.entry.kind == FaultKind::kSensorDropout) ++f.packets_dropped;
  }
}

void FollowerFaults::bias(const gnc::Vec3& leader_r, const gnc::Vec3& leader_v, gnc::Vec3* X, gnc::Vec3* Xd) const {
  if (bias_.isZero(0.0)) return;
  const gnc::HillFrame hf = gnc::hill_frame(gnc::leader_kinematics_j2(leader_r, leader_v, gnc::GravityModel{}));
  *X += hf.R.transpose() * bias_;
  *Xd += hf.Rd.transpose() * bias_;  // d/dt (R^T b), b constant in the Hill frame
}

void FollowerFaults::account(const StepUse& use) {
  for (Fault& f : faults_) {
    if (!f.on || !f.entry.is_thruster()) continue;
    const auto slot = static_cast<std::size_t>(f.entry.slot);
    f.delivered_N_s += use.slot_impulse[slot];
    f.as_commanded_N_s += use.slot_as_commanded[slot];
  }
}

nlohmann::json FollowerFaults::json() const {
  nlohmann::json list = nlohmann::json::array();
  for (const Fault& f : faults_) {
    const config::FaultEntry& e = f.entry;
    nlohmann::json j{{"kind", config::fault_kind_name(e.kind)}, {"start_s", e.start},
                     {"end_s", e.end ? nlohmann::json(*e.end) : nlohmann::json(nullptr)}, {"activated", f.ever}};
    if (f.ever) {
      j["active_from_s"] = f.from_s;
      j["active_to_s"] = f.to_s;
    }
    if (e.is_thruster()) {
      j["slot"] = e.slot;
      if (e.kind == FaultKind::kThrusterStuckOn) j["level"] = e.level;
      j["delivered_impulse_N_s"] = f.delivered_N_s;
      j["commanded_impulse_N_s"] = f.as_commanded_N_s;
      // > 0: the fault added impulse, < 0: it removed impulse the fsw commanded.
      j["impulse_change_N_s"] = f.delivered_N_s - f.as_commanded_N_s;
    }
    if (e.kind == FaultKind::kSensorDropout) j["packets_dropped"] = f.packets_dropped;
    if (e.kind == FaultKind::kSensorBias) j["position_m"] = e.position_m;
    list.push_back(j);
  }
  return list;
}

}  // namespace fsw::sim
