#include "io/dds/executive_link.hpp"

namespace fsw::io::dds {

namespace {

template <typename T, typename A>
void copy_array(const A& from, T* to) noexcept {
  for (std::size_t i = 0; i < from.size(); ++i) {
    to[i] = from[i];
  }
}

}  // namespace

void to_wire(const interfaces::TelemetrySample& s, TelemetrySample* w) noexcept {
  *w = TelemetrySample{};
  w->step = s.step;
  w->t = s.t;
  w->mode = s.mode;
  w->gnc_status = s.gnc_status;
  w->e1 = s.e1;
  w->e2 = s.e2;
  w->e3_deg = s.e3_deg;
  w->e4 = s.e4;
  copy_array(s.force_eci, w->force_eci);
  copy_array(s.torque_body, w->torque_body);
  copy_array(s.separation, w->separation);
  w->separation_rank = s.separation_rank;
  copy_array(s.thrust_n, w->thrust_n);
  w->rho0 = s.rho0;
  w->alpha = s.alpha;
  w->beta = s.beta;
  w->sensor_accepted = s.sensor_accepted;
  w->sensor_rejected = s.sensor_rejected;
  w->stale_ticks = s.stale_ticks;
  w->gnc_failures = s.gnc_failures;
  w->saturations = s.saturations;
  w->can_tx_errors = s.can_tx_errors;
  w->rx_errors = s.rx_errors;
  w->mode_changes = s.mode_changes;
  w->overruns = s.overruns;
  w->slips = s.slips;
  w->cycle_last_ns = s.cycle_last_ns;
  w->cycle_max_ns = s.cycle_max_ns;
  w->commands_accepted = s.commands_accepted;
  w->commands_rejected = s.commands_rejected;
}

bool DdsGroundPort::publish_telemetry(const interfaces::TelemetrySample& sample) noexcept {
  to_wire(sample, &wire_);
  return bridge_->push_telemetry(wire_);  // a full queue is counted by the bridge
}

bool DdsGroundPort::publish_event(const interfaces::GroundEvent& event) noexcept {
  return bridge_->push_event(event.severity, event.t, event.text.data());
}

bool DdsGroundPort::poll_telecommand(interfaces::Telecommand* out) noexcept { return bridge_->poll_telecommand(out); }

bool DdsGroundPort::acknowledge(const interfaces::Telecommand& cmd, const interfaces::CommandOutcome& outcome) noexcept {
  return bridge_->acknowledge(cmd, outcome.stage, outcome.reason);
}

std::uint64_t DdsGroundPort::telecommands_rejected_at_port() const noexcept {
  const BridgeCounters c = bridge_->counters();
  return c.commands_dropped + c.commands_malformed + c.commands_unauthentic + c.retire_refused;
}

}  // namespace fsw::io::dds
