#include "executive/gnc_cycle.hpp"

#include "executive/actuation.hpp"
#include "executive/sensor_boundary.hpp"

namespace fsw::executive {

bool GncCycle::init(const GncConfig& config) {
  config_ = config;
  modes_ = ModeManager{};
  const bool plan_ok = reconfig_.init(&config_.reconfig);
  keep_.init(&config_);
  laws_.fill(&zero_thrust_);
  laws_[interfaces::mode_index(Mode::kKeep)] = &keep_;
  laws_[interfaces::mode_index(Mode::kReconfig)] = &reconfig_;
  last_law_ = interfaces::kModeCount;
  modes_.set_reconfig_available(plan_ok);
  counters_ = GncCounters{};
  have_pending_ = false;
  last_step_ = -1;
  stale_run_ = 0;
  failure_run_ = 0;
  (void)modes_.request(Mode::kStandby, ModeReason::kInit, 0);
  if (config_.initial_mode != Mode::kStandby) {
    (void)modes_.request(config_.initial_mode, ModeReason::kCommand, 0);
  }
  return plan_ok || !config_.reconfig.enabled;
}

io::SensorCheck GncCycle::offer_sensor(const formation_sensor_t& m) {
  const io::SensorCheck c = io::validate_sensor(m, config_.limits, last_step_);
  if (c != io::SensorCheck::kOk) {
    ++counters_.sensor_rejected[static_cast<std::size_t>(c)];
    return c;
  }
  ++counters_.sensor_accepted;
  last_step_ = m.step;
  pending_ = to_measurement(m);
  have_pending_ = true;
  return c;
}

bool GncCycle::stale_tick(std::uint64_t tick) {
  if (have_pending_) {
    have_pending_ = false;
    stale_run_ = 0;
    return true;
  }
  if (last_step_ < 0) {
    return false;  // nothing received yet: data cannot be stale before it has started
  }
  ++counters_.stale_ticks;
  ++stale_run_;
  if (stale_run_ >= config_.stale_limit && modes_.mode() != Mode::kSafe) {
    (void)modes_.request(Mode::kSafe, ModeReason::kStaleSensor, tick);
  }
  return false;
}

void GncCycle::step(std::uint64_t tick, CycleOutput* out) {
  out->command_ready = false;
  if (!stale_tick(tick)) {
    return;
  }
  const gnc::Measurement& m = pending_;
  out->step = m.step;
  out->t = m.t;
  out->law = gnc::fk::ControlOutput{};
  out->reconfig = ReconfigTelemetry{};
  out->pd = PdTelemetry{};
  out->force_eci.setZero();
  out->torque_body.setZero();
  const std::size_t index = interfaces::mode_index(modes_.mode());
  ModeLaw& law = *laws_[index < laws_.size() ? index : interfaces::mode_index(Mode::kSafe)];
  if (index != last_law_) {
    law.enter();
    last_law_ = index;
  }
  ModeCommand cmd{};
  respond(law.step(m, *out, counters_, cmd), m.step);
  actuate(cmd, modes_.mode(), m.step, config_.max_thrust, out, &counters_);
}

void GncCycle::respond(LawOutcome outcome, std::int64_t step) {
  const auto cycle = static_cast<std::uint64_t>(step);
  if (outcome == LawOutcome::kOk) {
    failure_run_ = 0;
  } else if (outcome == LawOutcome::kComplete) {
    failure_run_ = 0;
    (void)modes_.request(Mode::kStandby, ModeReason::kComplete, cycle);
  } else if (outcome == LawOutcome::kFailed) {
    ++counters_.gnc_failures;
    ++failure_run_;
    if (failure_run_ >= config_.failure_limit) {
      (void)modes_.request(Mode::kSafe, ModeReason::kGncFailure, cycle);
    }
  }
}

bool GncCycle::set_rho0(double rho0_m) { return keep_.set_rho0(rho0_m, last_step_ >= 0 ? &pending_ : nullptr); }

bool GncCycle::set_gains(double alpha, double beta) { return keep_.set_gains(alpha, beta); }

bool GncCycle::set_target_offset(const gnc::Vec3& offset_eci) { return keep_.set_target_offset(offset_eci); }

bool GncCycle::start_reconfig(double size_m, double duration_s) {
  if (!config_.reconfig.enabled || last_step_ < 0 ||
      (modes_.mode() != Mode::kStandby && modes_.mode() != Mode::kKeep)) {
    return false;
  }
  constexpr double kLeadS = 10.0;  // the command is acknowledged well before the thrusters start
  if (reconfig_.replan(pending_, size_m, duration_s, kLeadS) != gnc::Status::kOk) {
    ++counters_.replan_failures;
    return false;
  }
  ++counters_.replans;
  return modes_.request(Mode::kReconfig, ModeReason::kCommand, static_cast<std::uint64_t>(last_step_));
}

}  // namespace fsw::executive
