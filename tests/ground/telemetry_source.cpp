// ground-test-source: a stand-in for the flight executive on the ground link, used by the
// ground tests until the executive is wired to the DDS bridge. It drives fsw::io::dds::DdsBridge
// exactly as the executive's control thread would: one push_telemetry() per control cycle,
// push_event() on mode changes, poll_telecommand() + validate_telecommand() + acknowledge()
// for every telecommand.
//
// The "formation" here is synthetic: the radius error follows the Baumgarte error dynamics
// e1'' + alpha e1' + beta e1 = 0 that the formation-keeping law imposes (Eq. 8-9), integrated at
// one mission second per control cycle, so a change of rho0 by telecommand shows up as a step in
// e1 that then converges to zero against the new radius. It is not the GNC law or the plant.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>
#include <vector>
#include <algorithm>

#include "io/dds/dds_bridge.hpp"
#include "io/dds/link_security.hpp"

namespace fd = fsw::io::dds;

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ground-test-source: synthetic flight telemetry through the DDS bridge"};
  double rate_hz = 10.0;
  double duration = 10.0;
  double dt_mission = 1.0;
  double rho0 = 2000.0;
  double alpha = 0.5;
  double beta = 0.1;
  double initial_error = 50.0;
  int startup_events = 3;
  double spike_at = -1.0;
  double spike_value = 0.0;
  std::uint32_t spacecraft = 1;
  std::string mode_name = "keep";
  std::string summary_path;
  bool wake = false;
  double idle_ms = 1.0;
  app.add_flag("--wake", wake, "wake the bridge thread on every push (BridgeConfig::wake_on_push)");
  app.add_option("--idle-ms", idle_ms, "bridge poll period, ms");
  app.add_option("--rate", rate_hz, "control cycles per second");
  app.add_option("--duration", duration, "seconds to run");
  app.add_option("--dt", dt_mission, "mission seconds per control cycle");
  app.add_option("--rho0", rho0, "initial PCO radius, m");
  app.add_option("--alpha", alpha, "initial Baumgarte alpha");
  app.add_option("--beta", beta, "initial Baumgarte beta");
  app.add_option("--initial-error", initial_error, "initial radius error e1, m");
  app.add_option("--events", startup_events, "number of events published at start");
  app.add_option("--spike-at", spike_at, "wall second at which e1 gets a one-second offset (limits tests)");
  app.add_option("--spike-value", spike_value, "that offset, m");
  app.add_option("--spacecraft", spacecraft, "spacecraft id");
  app.add_option("--mode", mode_name, "initial mode")->check(CLI::IsMember({"standby", "keep"}));
  app.add_option("--summary", summary_path, "JSON summary at exit");
  fd::LinkSecurityOptions sec;  // the fsw's options, the fsw's code (link_security.hpp)
  app.add_option("--command-keys", sec.command_keys, "telecommand key file");
  app.add_option("--auth-state", sec.auth_state, "anti-replay state file");
  app.add_flag("--auth-state-init", sec.auth_state_init, "create the state if missing");
  app.add_flag("--insecure", sec.insecure, "accept unauthenticated telecommands");
  app.add_flag("--insecure-transport", sec.insecure_transport, "run without DDS Security (commands authenticated)");
  CLI11_PARSE(app, argc, argv);

  fd::BridgeConfig bc{};
  bc.spacecraft_id = spacecraft;
  bc.wake_on_push = wake;
  bc.idle_wait_ns = static_cast<std::int64_t>(idle_ms * 1e6);
  static fsw::security::CommandAuthenticator auth;
  std::string sec_error, sec_warning;
  if (!fd::setup_link_security(sec, &auth, &bc, &sec_error, &sec_warning)) {
    std::fprintf(stderr, "ground-test-source: %s\n", sec_error.c_str());
    return 2;
  }
  fd::DdsBridge bridge(bc);
  if (!bridge.start()) {
    std::fprintf(stderr, "ground-test-source: cannot start the DDS bridge\n");
    return 3;
  }
  fd::announce_link_security(sec, &bridge, sec_warning);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  fd::FlightState state{};
  state.mode = mode_name == "keep" ? fd::Mode::kKeep : fd::Mode::kStandby;
  double r = rho0 + initial_error;  // current radius
  double rdot = 0.0;
  double t = 0.0;
  std::uint32_t accepted = 0, rejected = 0, mode_changes = 0;
  char text[120];
  for (int i = 0; i < startup_events; ++i) {
    std::snprintf(text, sizeof text, "startup event %d of %d", i + 1, startup_events);
    bridge.push_event(fd::Severity::kInfo, t, text);
  }
  std::snprintf(text, sizeof text, "mode BOOT -> %s (init)", fsw::interfaces::mode_name(state.mode));
  bridge.push_event(fd::Severity::kInfo, t, text);

  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate_hz));
  const auto start = std::chrono::steady_clock::now();
  auto next = start;
  std::int64_t cycle_max = 0;
  std::vector<std::int64_t> cycle_ns;
  const auto cycles = static_cast<std::int64_t>(duration * rate_hz);
  for (std::int64_t step = 0; step < cycles && g_stop == 0; ++step) {
    std::this_thread::sleep_until(next);
    next += period;
    const std::int64_t c0 = fd::monotonic_now_ns();
    // Telecommands (bounded by the queue depth).
    fd::Telecommand cmd{};
    while (bridge.poll_telecommand(&cmd)) {
      const fd::Verdict v = fd::validate_telecommand(cmd, state);
      if (!v.accepted) {
        ++rejected;
        bridge.acknowledge(cmd, fd::Stage::kRejected, v.reason);
        std::snprintf(text, sizeof text, "command %s rejected: %s", fd::to_string(cmd.kind), fd::to_string(v.reason));
        bridge.push_event(fd::Severity::kWarning, t, text);
        continue;
      }
      ++accepted;
      bridge.acknowledge(cmd, fd::Stage::kAccepted, fd::RejectReason::kNone);
      switch (cmd.kind) {
        case fd::CommandKind::kSetMode: {
          const auto to = static_cast<fd::Mode>(static_cast<int>(cmd.args[0]));
          if (to != state.mode) {
            std::snprintf(text, sizeof text, "mode %s -> %s (command)", fsw::interfaces::mode_name(state.mode), fsw::interfaces::mode_name(to));
            bridge.push_event(fd::Severity::kInfo, t, text);
            state.mode = to;
            ++mode_changes;
          }
          break;
        }
        case fd::CommandKind::kSetRho0:
          std::snprintf(text, sizeof text, "rho0 %.1f m -> %.1f m", rho0, cmd.args[0]);
          bridge.push_event(fd::Severity::kInfo, t, text);
          rho0 = cmd.args[0];
          break;
        case fd::CommandKind::kSetGains:
          alpha = cmd.args[0];
          beta = cmd.args[1];
          break;
        default:
          break;
      }
      bridge.acknowledge(cmd, fd::Stage::kExecuted, fd::RejectReason::kNone);
    }
    // Synthetic error dynamics (controlled only in KEEP).
    double e1 = r - rho0;
    double acc = 0.0;
    if (state.mode == fd::Mode::kKeep) {
      acc = -alpha * rdot - beta * e1;
    }
    rdot += acc * dt_mission;
    r += rdot * dt_mission;
    t += dt_mission;
    e1 = r - rho0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double spike = (spike_at >= 0.0 && wall >= spike_at && wall < spike_at + 1.0) ? spike_value : 0.0;

    fd::TelemetrySample s{};
    s.step = step;
    s.t = t;
    s.mode = static_cast<std::uint8_t>(state.mode);
    s.gnc_status = 0;
    s.e1 = e1 + spike;
    s.e2 = 0.1 * e1 * std::cos(0.01 * t);
    s.e3_deg = 0.01 * std::exp(-t / 100.0);
    s.e4 = 1e-9 * std::cos(t);
    const double m = 6.5;
    s.force_eci[0] = m * acc * 0.5;
    s.force_eci[1] = m * acc * std::cos(0.001 * t);
    s.force_eci[2] = m * acc * std::sin(0.001 * t);
    for (int i = 0; i < 3; ++i) s.torque_body[i] = 1e-6 * std::sin(0.01 * t + i);
    for (int i = 0; i < 12; ++i) {
      const double f = s.force_eci[i % 3] * ((i / 3) % 2 == 0 ? 1.0 : -1.0) / 2.0;
      s.thrust_n[i] = std::min(0.01, std::max(0.0, f));
    }
    s.separation_rank = 2;
    s.rho0 = rho0;
    s.alpha = alpha;
    s.beta = beta;
    s.sensor_accepted = static_cast<std::uint32_t>(step + 1);
    s.mode_changes = mode_changes;
    s.commands_accepted = accepted;
    s.commands_rejected = rejected;
    const std::int64_t c1 = fd::monotonic_now_ns();
    s.cycle_last_ns = c1 - c0;
    cycle_max = std::max(cycle_max, s.cycle_last_ns);
    s.cycle_max_ns = cycle_max;
    bridge.push_telemetry(s);
    cycle_ns.push_back(fd::monotonic_now_ns() - c0);
  }
  bridge.push_event(fd::Severity::kInfo, t, "source: end of run");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  bridge.stop();  // the bridge thread has ended: its counters and the authenticator's agree
  const fd::BridgeCounters c = bridge.counters();
  std::sort(cycle_ns.begin(), cycle_ns.end());
  auto pct = [&](double p) {
    return cycle_ns.empty() ? 0.0 : static_cast<double>(cycle_ns[static_cast<std::size_t>(p / 100.0 * static_cast<double>(cycle_ns.size() - 1))]) / 1e3;
  };
  nlohmann::json j = {{"cycles", cycle_ns.size()},
                      {"telemetry_written", c.telemetry_written},
                      {"telemetry_dropped", c.telemetry_dropped},
                      {"events_written", c.events_written},
                      {"acks_written", c.acks_written},
                      {"commands_received", c.commands_received},
                      {"commands_accepted", accepted},
                      {"commands_rejected", rejected},
                      {"write_errors", c.write_errors},
                      {"commands_unauthentic", c.commands_unauthentic},
                      {"commands_queue_full", c.commands_dropped},
                      {"keys_retired", c.keys_retired},
                      {"retire_refused", c.retire_refused},
                      {"commands_reader_full", c.commands_reader_full},
                      {"crl_reloads", c.crl_reloads},
                      {"crl_reload_failures", c.crl_reload_failures},
                      {"ack_lanes_recycled", c.ack_lanes_recycled},
                      {"ack_lane_misses", c.ack_lane_misses},
                      {"auth_bad_mac", auth.counters().bad_mac},
                      {"auth_unknown_key", auth.counters().unknown_key},
                      {"auth_unauthenticated", auth.counters().unauthenticated},
                      {"auth_replay", auth.counters().replay},
                      {"auth_old_sequence", auth.counters().old_sequence},
                      {"auth_state_unavailable", auth.counters().state_unavailable},
                      {"rho0", rho0},
                      {"final_e1", r - rho0},
                      {"cycle_us", {{"p50", pct(50)}, {"p99", pct(99)}, {"max", pct(100)}}}};
  if (!summary_path.empty()) std::ofstream(summary_path) << j.dump(2) << "\n";
  std::fprintf(stderr, "ground-test-source: %s\n", j.dump().c_str());
  return 0;
}
