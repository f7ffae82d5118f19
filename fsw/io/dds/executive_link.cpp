#include "io/dds/executive_link.hpp"

#include <cstdio>

namespace fsw::io::dds {

void fill_telemetry(const executive::CycleOutput& out, const executive::GncCycle& gnc,
                    const executive::RateGroupScheduler& scheduler, const ExecutiveHealth& health,
                    TelemetrySample* s) noexcept {
  *s = TelemetrySample{};
  s->step = out.step;
  s->t = out.t;
  s->mode = static_cast<std::uint8_t>(gnc.modes().mode());
  s->gnc_status = static_cast<std::uint8_t>(out.law.status);
  s->e1 = out.law.errors.e1;
  s->e2 = out.law.errors.e2;
  s->e3_deg = out.law.errors.e3_deg;
  s->e4 = out.law.errors.e4;
  for (int i = 0; i < 3; ++i) {
    s->force_eci[i] = out.force_eci(i);
    s->torque_body[i] = out.torque_body(i);
    s->separation[i] = out.law.separation(i);
  }
  s->separation_rank = out.law.separation_rank;
  for (std::size_t i = 0; i < interfaces::can::kNumThrusters; ++i) {
    s->thrust_n[i] = out.command.thrust_n[i];
  }
  const auto& fk = gnc.config().fk;
  s->rho0 = fk.rho0;
  s->alpha = fk.gains[0].alpha;
  s->beta = fk.gains[0].beta;
  const executive::GncCounters& c = gnc.counters();
  s->sensor_accepted = c.sensor_accepted;
  s->sensor_rejected = c.sensor_rejected_total();
  s->stale_ticks = c.stale_ticks;
  s->gnc_failures = c.gnc_failures;
  s->saturations = c.saturations;
  s->can_tx_errors = health.can_tx_errors;
  s->rx_errors = health.rx_errors;
  s->mode_changes = gnc.modes().transitions();
  s->overruns = scheduler.total_overruns();
  s->slips = scheduler.slips();
  if (scheduler.size() > 0) {
    s->cycle_last_ns = scheduler.stats(0).last_ns;
    s->cycle_max_ns = scheduler.stats(0).max_ns;
  }
  s->commands_accepted = health.commands_accepted;
  s->commands_rejected = health.commands_rejected;
}

namespace {

bool has_hook(const ParameterHooks& h, CommandKind k) noexcept {
  switch (k) {
    case CommandKind::kSetRho0: return h.set_rho0 != nullptr;
    case CommandKind::kSetGains: return h.set_gains != nullptr;
    case CommandKind::kSetTarget: return h.set_target != nullptr;
    case CommandKind::kStartReconfig: return h.start_reconfig != nullptr;
    default: return true;
  }
}

bool apply(const Telecommand& c, executive::ModeManager* modes, const ParameterHooks& h,
           std::uint64_t cycle) noexcept {
  const auto& a = c.args;
  switch (c.kind) {
    case CommandKind::kNoop: return true;
    case CommandKind::kSetMode:
      return modes->request(static_cast<Mode>(static_cast<std::uint8_t>(a[0])), executive::ModeReason::kCommand,
                            cycle);
    case CommandKind::kSetRho0: return h.set_rho0(h.context, a[0]);
    case CommandKind::kSetGains: return h.set_gains(h.context, a[0], a[1]);
    case CommandKind::kSetTarget: return h.set_target(h.context, a[0], a[1], a[2]);
    case CommandKind::kStartReconfig: return h.start_reconfig(h.context, a[0], a[1]);
    case CommandKind::kCount: break;
  }
  return false;
}

}  // namespace

int service_telecommands(DdsBridge* bridge, executive::ModeManager* modes, const ParameterHooks& hooks,
                         std::uint64_t cycle, ExecutiveHealth* health, int max_commands) noexcept {
  int n = 0;
  Telecommand c{};
  while (n < max_commands && bridge->poll_telecommand(&c)) {
    ++n;
    FlightState st{};
    st.mode = modes->mode();
    st.reconfig_available = hooks.start_reconfig != nullptr;
    Verdict v = validate_telecommand(c, st);
    if (v.accepted && !has_hook(hooks, c.kind)) {
      v = Verdict{false, RejectReason::kNotAvailable};
    }
    if (!v.accepted) {
      ++health->commands_rejected;
      (void)bridge->acknowledge(c, Stage::kRejected, v.reason);
      continue;
    }
    ++health->commands_accepted;
    (void)bridge->acknowledge(c, Stage::kAccepted, RejectReason::kNone);
    const bool ok = apply(c, modes, hooks, cycle);
    (void)bridge->acknowledge(c, ok ? Stage::kExecuted : Stage::kFailed,
                              ok ? RejectReason::kNone : RejectReason::kExecutionRefused);
  }
  return n;
}

bool push_mode_event(DdsBridge* bridge, const executive::ModeEvent& e, double t) noexcept {
  char text[120];
  std::snprintf(text, sizeof text, "mode %s -> %s (%s) cycle %llu", executive::to_string(e.from),
                executive::to_string(e.to), executive::to_string(e.reason),
                static_cast<unsigned long long>(e.cycle));
  Severity sev = Severity::kInfo;
  if (e.to == Mode::kSafe || e.reason == executive::ModeReason::kRefused) {
    sev = Severity::kWarning;
  }
  if (e.reason == executive::ModeReason::kStaleSensor || e.reason == executive::ModeReason::kGncFailure) {
    sev = Severity::kError;
  }
  return bridge->push_event(sev, t, text);
}

ParameterHooks gnc_parameter_hooks(executive::GncCycle* gnc) noexcept {
  ParameterHooks h{};
  h.context = gnc;
  h.set_rho0 = [](void* c, double r) { return static_cast<executive::GncCycle*>(c)->set_rho0(r); };
  h.set_gains = [](void* c, double a, double b) { return static_cast<executive::GncCycle*>(c)->set_gains(a, b); };
  h.set_target = [](void* c, double x, double y, double z) {
    return static_cast<executive::GncCycle*>(c)->set_target_offset(gnc::Vec3(x, y, z));
  };
  if (gnc->config().reconfig.enabled) {  // a two-thruster vehicle is configured
    h.start_reconfig = [](void* c, double size, double duration) {
      return static_cast<executive::GncCycle*>(c)->start_reconfig(size, duration);
    };
  }
  return h;
}

void DdsGroundPort::service_commands(executive::GncCycle* gnc, std::uint64_t tick) noexcept {
  const double rho0 = gnc->rho0_commanded();
  const auto gains = gnc->config().fk.gains[0];
  const gnc::Vec3 target = gnc->target_offset_commanded();
  const std::uint32_t replans = gnc->counters().replans;
  if (service_telecommands(bridge_, &gnc->modes(), gnc_parameter_hooks(gnc), tick, &health_) == 0) {
    return;
  }
  // Each executed parameter change is also an event, so the log says what changed and when.
  char text[120];
  const double t = last_t_;
  const double slew = gnc->config().rho0_rate;
  if (gnc->rho0_commanded() != rho0) {
    std::snprintf(text, sizeof text, "rho0 %.1f m -> %.1f m (slew %.3g m/s)", rho0, gnc->rho0_commanded(), slew);
    (void)bridge_->push_event(Severity::kInfo, t, text);  // a full queue is counted by the bridge
  }
  const auto now = gnc->config().fk.gains[0];
  if (now.alpha != gains.alpha || now.beta != gains.beta) {
    std::snprintf(text, sizeof text, "gains alpha %.4g beta %.4g -> alpha %.4g beta %.4g", gains.alpha,
                  gains.beta, now.alpha, now.beta);
    (void)bridge_->push_event(Severity::kInfo, t, text);  // a full queue is counted by the bridge
  }
  const gnc::Vec3& goal = gnc->target_offset_commanded();
  if (goal != target) {
    std::snprintf(text, sizeof text, "pointing target: leader centre + (%.1f, %.1f, %.1f) m ECI", goal(0), goal(1),
                  goal(2));
    (void)bridge_->push_event(Severity::kInfo, t, text);  // a full queue is counted by the bridge
  }
  if (gnc->counters().replans != replans) {
    const auto& p = gnc->reconfig_plan();
    const double e = gnc->plan_epoch();
    std::snprintf(text, sizeof text, "reconfig planned: start t=%.1f s, end t=%.1f s (%.0f s), J=%.4e m^2/s^3",
                  e + p.t0, e + p.tf, p.tf - p.t0, p.cost);
    (void)bridge_->push_event(Severity::kInfo, t, text);  // a full queue is counted by the bridge
  }
}

void DdsGroundPort::publish_telemetry(const executive::CycleOutput& out, const executive::GncCycle& gnc,
                                      const executive::RateGroupScheduler& scheduler,
                                      const executive::ExecutiveCounters& counters) noexcept {
  last_t_ = out.t;
  health_.can_tx_errors = counters.can_tx_errors;
  health_.rx_errors = counters.rx_errors;
  fill_telemetry(out, gnc, scheduler, health_, &sample_);
  // A full queue is counted by the bridge (and reported in the next sample), never waited on.
  (void)bridge_->push_telemetry(sample_);
}

void DdsGroundPort::publish_mode_event(const executive::ModeEvent& e, double t) noexcept {
  (void)push_mode_event(bridge_, e, t);  // a full queue is counted by the bridge
}

}  // namespace fsw::io::dds
