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
  last_valid_ns_ = 0;
  last_accept_ns_ = 0;
  resync_step_ = -1;
  resync_run_ = 0;
  failure_run_ = 0;
  (void)modes_.request(Mode::kStandby, ModeReason::kInit, 0);
  if (config_.initial_mode != Mode::kStandby) {
    (void)modes_.request(config_.initial_mode, ModeReason::kCommand, 0);
  }
  return plan_ok || !config_.reconfig.enabled;
}

io::SensorCheck GncCycle::offer_sensor(const formation_sensor_t& m, std::int64_t now_ns) {
  io::SensorCheck c = io::validate_sensor(m, config_.limits, last_step_);
  if (c == io::SensorCheck::kOk || c == io::SensorCheck::kStepJump) {
    c = judge_sequence(m, now_ns, c);
  }
  if (c != io::SensorCheck::kOk) {
    ++counters_.sensor_rejected[static_cast<std::size_t>(c)];
    return c;
  }
  resync_run_ = 0;  // an accepted packet ends any run of jumps
  ++counters_.sensor_accepted;
  last_step_ = m.step;
  last_accept_ns_ = now_ns;
  pending_ = to_measurement(m);
  have_pending_ = true;
  return c;
}

// The step is the sender's claim, so it alone never decides (docs/sil.md, "Validation"). The
// next step (last + 1) is taken at once. Any step past it is judged by the fsw's own clock: while
// the stream is live (a packet accepted less than kJumpSilencePeriods base periods ago) the
// plant's next packet is still to come and a jump is refused, so a forger interleaved with a live
// plant can neither move the window nor lock the plant out. After that silence a step within
// max_step_gap is a lost datagram or two and is taken; a step beyond it (a plant restarted far
// ahead, a long outage) only as the resync_packets-th of consecutive agreeing jump packets.
io::SensorCheck GncCycle::judge_sequence(const formation_sensor_t& m, std::int64_t now_ns, io::SensorCheck c) {
  if (last_step_ < 0 || m.step == last_step_ + 1) {
    return c;  // the first packet, or the next one (c is kOk: within the window)
  }
  const std::int64_t silence_ns = kJumpSilencePeriods * config_.base_period_ns;
  if (now_ns - last_accept_ns_ < silence_ns) {
    return io::SensorCheck::kJumpWhileLive;
  }
  if (c == io::SensorCheck::kOk) {
    return c;
  }
  if (!resync(m)) {
    return c;
  }
  ++counters_.sensor_resyncs;
  return io::SensorCheck::kOk;
}

// One more packet of a run of jump packets, each otherwise valid and each within max_step_gap
// after the previous one; true once the run is resync_packets long.
bool GncCycle::resync(const formation_sensor_t& m) {
  if (io::validate_sensor(m, config_.limits, -1) != io::SensorCheck::kOk) {
    return false;  // the rest of the packet is bad too: counted as the jump
  }
  if (resync_run_ > 0 && m.step > resync_step_ && m.step - resync_step_ <= config_.limits.max_step_gap) {
    ++resync_run_;
  } else {
    resync_run_ = 1;
  }
  resync_step_ = m.step;
  return resync_run_ >= config_.limits.resync_packets;
}

bool GncCycle::stale_tick(std::uint64_t tick, std::int64_t now_ns) {
  if (have_pending_) {
    have_pending_ = false;
    last_valid_ns_ = now_ns;
    return true;
  }
  if (last_step_ < 0) {
    return false;  // nothing received yet: data cannot be stale before it has started
  }
  ++counters_.stale_ticks;
  const std::int64_t limit_ns = static_cast<std::int64_t>(config_.stale_limit) * config_.base_period_ns;
  if (now_ns - last_valid_ns_ >= limit_ns && modes_.mode() != Mode::kSafe) {
    (void)modes_.request(Mode::kSafe, ModeReason::kStaleSensor, tick);
  }
  return false;
}

bool GncCycle::zero_thrust_hold(std::array<io::CanFrame, interfaces::can::kThrCmdFrames>* frames) {
  const std::size_t index = interfaces::mode_index(modes_.mode());
  if (last_step_ < 0 || index >= laws_.size() || laws_[index] != &zero_thrust_) {
    return false;
  }
  io::ThrusterCommand c{};
  c.seq = static_cast<std::uint8_t>(last_step_ % interfaces::can::kSeqModulo);
  c.mode = modes_.mode();
  if (io::encode_thruster_command(c, frames) != io::CodecStatus::kOk) {
    ++counters_.encode_failures;
    return false;
  }
  ++counters_.zero_holds;
  return true;
}

void GncCycle::step(std::uint64_t tick, std::int64_t now_ns, CycleOutput* out) {
  out->command_ready = false;
  if (!stale_tick(tick, now_ns)) {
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
