#include "executive/ground_service.hpp"

#include <cstdarg>
#include <cstdio>

#include "io/dds/telecommand.hpp"

namespace fsw::executive {
namespace {

using interfaces::CommandKind;
using interfaces::GroundPort;
using interfaces::RejectReason;
using interfaces::Severity;
using interfaces::Stage;
using interfaces::Telecommand;

__attribute__((format(printf, 4, 5))) bool raise(GroundPort* port, Severity severity, double t, const char* fmt,
                                                 ...) noexcept {
  interfaces::GroundEvent e{};
  e.severity = severity;
  e.t = t;
  std::va_list args;
  va_start(args, fmt);
  std::vsnprintf(e.text.data(), e.text.size(), fmt, args);
  va_end(args);
  return port->publish_event(e);  // a full queue is counted by the port
}

bool set_rho0(GroundPort* port, GncCycle* gnc, double rho0, double t) noexcept {
  const double from = gnc->rho0_commanded();
  if (!gnc->set_rho0(rho0)) {
    return false;
  }
  (void)raise(port, Severity::kInfo, t, "rho0 %.1f m -> %.1f m (slew %.3g m/s)", from, gnc->rho0_commanded(),
              gnc->config().rho0_rate);
  return true;
}

bool set_gains(GroundPort* port, GncCycle* gnc, double alpha, double beta, double t) noexcept {
  const auto from = gnc->config().fk.gains[0];
  if (!gnc->set_gains(alpha, beta)) {
    return false;
  }
  const auto now = gnc->config().fk.gains[0];
  (void)raise(port, Severity::kInfo, t, "gains alpha %.4g beta %.4g -> alpha %.4g beta %.4g", from.alpha,
              from.beta, now.alpha, now.beta);
  return true;
}

bool set_target(GroundPort* port, GncCycle* gnc, const gnc::Vec3& offset, double t) noexcept {
  if (!gnc->set_target_offset(offset)) {
    return false;
  }
  const gnc::Vec3& goal = gnc->target_offset_commanded();
  (void)raise(port, Severity::kInfo, t, "pointing target: leader centre + (%.1f, %.1f, %.1f) m ECI", goal(0),
              goal(1), goal(2));
  return true;
}

bool start_reconfig(GroundPort* port, GncCycle* gnc, double size_m, double duration_s, double t) noexcept {
  if (!gnc->start_reconfig(size_m, duration_s)) {
    return false;
  }
  const auto& p = gnc->reconfig_plan();
  const double e = gnc->plan_epoch();
  (void)raise(port, Severity::kInfo, t, "reconfig planned: start t=%.1f s, end t=%.1f s (%.0f s), J=%.4e m^2/s^3",
              e + p.t0, e + p.tf, p.tf - p.t0, p.cost);
  return true;
}

bool apply(GroundPort* port, const Telecommand& c, GncCycle* gnc, std::uint64_t cycle, double t) noexcept {
  const auto& a = c.args;
  switch (c.kind) {
    case CommandKind::kNoop: return true;
    case CommandKind::kSetMode:
      return gnc->modes().request(static_cast<Mode>(static_cast<std::uint8_t>(a[0])), ModeReason::kCommand, cycle);
    case CommandKind::kSetRho0: return set_rho0(port, gnc, a[0], t);
    case CommandKind::kSetGains: return set_gains(port, gnc, a[0], a[1], t);
    case CommandKind::kSetTarget: return set_target(port, gnc, gnc::Vec3(a[0], a[1], a[2]), t);
    case CommandKind::kStartReconfig: return start_reconfig(port, gnc, a[0], a[1], t);
    case CommandKind::kRetireKey: break;  // key management is the link's (not available here)
    case CommandKind::kCount: break;
  }
  return false;
}

interfaces::Verdict verdict(const Telecommand& c, const GncCycle& gnc, const CommandAvailability& available) noexcept {
  interfaces::FlightState st{};
  st.mode = gnc.modes().mode();
  st.reconfig_available = available.has(CommandKind::kStartReconfig);
  const interfaces::Verdict v = io::dds::validate_telecommand(c, st);
  if (v.accepted && !available.has(c.kind)) {
    return interfaces::Verdict{false, RejectReason::kNotAvailable};
  }
  return v;
}

}  // namespace

CommandAvailability CommandAvailability::for_cycle(const GncCycle& gnc) noexcept {
  CommandAvailability a{};
  a.kind.fill(true);
  a.set(CommandKind::kStartReconfig, gnc.config().reconfig.enabled);  // a two-thruster vehicle is configured
  a.set(CommandKind::kRetireKey, false);  // carried out by the link's authenticator, never by the executive
  return a;
}

int service_telecommands(GroundPort* port, GncCycle* gnc, const CommandAvailability& available, std::uint64_t cycle,
                         double t, ExecutiveCounters* counters, int max_commands) noexcept {
  int n = 0;
  Telecommand c{};
  while (n < max_commands && port->poll_telecommand(&c)) {
    ++n;
    const interfaces::Verdict v = verdict(c, *gnc, available);
    if (!v.accepted) {
      ++counters->commands_rejected;
      (void)port->acknowledge(c, {Stage::kRejected, v.reason});
      continue;
    }
    ++counters->commands_accepted;
    (void)port->acknowledge(c, {Stage::kAccepted, RejectReason::kNone});
    const bool ok = apply(port, c, gnc, cycle, t);
    (void)port->acknowledge(c, {ok ? Stage::kExecuted : Stage::kFailed,
                                ok ? RejectReason::kNone : RejectReason::kExecutionRefused});
  }
  return n;
}

void fill_telemetry(const CycleOutput& out, const GncCycle& gnc, const RateGroupScheduler& scheduler,
                    const ExecutiveCounters& counters, interfaces::TelemetrySample* s) noexcept {
  *s = interfaces::TelemetrySample{};
  s->step = out.step;
  s->t = out.t;
  s->mode = static_cast<std::uint8_t>(gnc.modes().mode());
  s->gnc_status = static_cast<std::uint8_t>(out.law.status);
  s->e1 = out.law.errors.e1;
  s->e2 = out.law.errors.e2;
  s->e3_deg = out.law.errors.e3_deg;
  s->e4 = out.law.errors.e4;
  for (int i = 0; i < 3; ++i) {
    s->force_eci[static_cast<std::size_t>(i)] = out.force_eci(i);
    s->torque_body[static_cast<std::size_t>(i)] = out.torque_body(i);
    s->separation[static_cast<std::size_t>(i)] = out.law.separation(i);
  }
  s->separation_rank = out.law.separation_rank;
  s->thrust_n = out.command.thrust_n;
  const auto& fk = gnc.config().fk;
  s->rho0 = fk.rho0;
  s->alpha = fk.gains[0].alpha;
  s->beta = fk.gains[0].beta;
  const GncCounters& c = gnc.counters();
  s->sensor_accepted = c.sensor_accepted;
  s->sensor_rejected = c.sensor_rejected_total();
  s->stale_ticks = c.stale_ticks;
  s->gnc_failures = c.gnc_failures;
  s->saturations = c.saturations;
  s->can_tx_errors = counters.can_tx_errors;
  s->rx_errors = counters.rx_errors;
  s->mode_changes = gnc.modes().transitions();
  s->overruns = scheduler.total_overruns();
  s->slips = scheduler.slips();
  if (scheduler.size() > 0) {
    s->cycle_last_ns = scheduler.stats(0).last_ns;
    s->cycle_max_ns = scheduler.stats(0).max_ns;
  }
  s->commands_accepted = counters.commands_accepted;
  s->commands_rejected = counters.commands_rejected_total();
}

bool publish_mode_event(GroundPort* port, const ModeEvent& e, double t) noexcept {
  Severity sev = Severity::kInfo;
  if (e.to == Mode::kSafe || e.reason == ModeReason::kRefused) {
    sev = Severity::kWarning;
  }
  if (e.reason == ModeReason::kStaleSensor || e.reason == ModeReason::kGncFailure) {
    sev = Severity::kError;
  }
  return raise(port, sev, t, "mode %s -> %s (%s) cycle %llu", to_string(e.from), to_string(e.to),
               to_string(e.reason), static_cast<unsigned long long>(e.cycle));
}

}  // namespace fsw::executive
