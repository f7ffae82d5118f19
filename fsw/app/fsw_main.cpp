// fsw: the flight software of one follower spacecraft. Reads sensor packets from LCM, runs the
// executive (control thread "gnc"), and puts thruster commands on the CAN bus (SocketCAN, or
// the same frames carried over LCM where the kernel has no CAN). With --ground it also publishes
// telemetry and events over Cyclone DDS and takes telecommands (fsw/io/dds, docs/ground.md).
#include <pthread.h>

#include <CLI/CLI.hpp>
#include <toml++/toml.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <numbers>
#include <memory>
#include <string>
#include <thread>

#include "executive/executive.hpp"
#include "io/dds/dds_bridge.hpp"
#include "io/dds/executive_link.hpp"
#include "io/lcm_can_transport.hpp"
#include "io/socketcan_transport.hpp"

namespace {

fsw::executive::Executive* g_exec = nullptr;
extern "C" void on_signal(int) {
  if (g_exec != nullptr) {
    g_exec->stop();
  }
}

template <typename T>
T get(const toml::table& t, const char* section, const char* key, T fallback) {
  const auto v = t[section][key].value<T>();
  return v ? *v : fallback;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fsw: formation-flying follower flight software (executive + GNC)"};
  std::string config_path;
  std::string lcm_url = fsw::io::kDefaultLcmUrl;
  std::string lcm_url_out = fsw::io::kDefaultFswOutUrl;
  std::string can = "vcan0";
  std::string mode = "keep";
  std::uint64_t max_ticks = 0;
  bool quiet = false;
  int pd = -1;
  bool ground = false;
  std::uint32_t telemetry_every = 10;
  std::uint32_t spacecraft_id = 1;
  app.add_option("-c,--config", config_path, "scenario TOML with an [fsw] table (e.g. sim/scenarios/cho2013_sil.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--lcm-url", lcm_url, "LCM URL the sensor packets and mode commands arrive on (udpm with ttl=0, or memq)");
  app.add_option("--lcm-url-out", lcm_url_out, "LCM URL for the status and the CAN-over-LCM frames (may equal --lcm-url)");
  app.add_option("--can", can, "CAN interface for SocketCAN (e.g. vcan0), or 'lcm' for the loopback transport over LCM");
  app.add_option("--mode", mode, "mode after boot: standby, keep or reconfig (default: [fsw].mode, else keep)")
      ->check(CLI::IsMember({"standby", "keep", "reconfig"}));
  app.add_option("--max-ticks", max_ticks, "stop after this many base ticks (0: run until the plant ends the run)");
  app.add_option("--pd", pd, "PD add-on of Eq. (89) in KEEP: 1 on, 0 off (default: [fsw.pd].enabled, else off)")
      ->check(CLI::IsMember({0, 1}));
  app.add_flag("--ground", ground, "ground link over Cyclone DDS: telemetry, events, telecommands (CYCLONEDDS_URI selects the configuration)");
  app.add_option("--telemetry-every", telemetry_every, "with --ground: one telemetry sample every N control steps (mission time)")
      ->check(CLI::Range(1u, 100000u));
  app.add_option("--spacecraft-id", spacecraft_id, "with --ground: the DDS key of this follower's samples");
  app.add_flag("-q,--quiet", quiet, "no event lines on stderr");
  CLI11_PARSE(app, argc, argv);

  fsw::executive::ExecutiveConfig cfg{};
  auto& fk = cfg.gnc.fk;
  if (!config_path.empty()) {
    toml::table t;
    try {
      t = toml::parse_file(config_path);
    } catch (const toml::parse_error& e) {
      std::fprintf(stderr, "fsw: %s: %s\n", config_path.c_str(), e.what());
      return 2;
    }
    fk.mass = get(t, "fsw", "mass", fk.mass);
    if (const auto* arr = t["fsw"]["inertia"].as_array(); arr != nullptr && arr->size() == 3) {
      for (int i = 0; i < 3; ++i) {
        fk.inertia(i) = (*arr)[static_cast<std::size_t>(i)].value_or(fk.inertia(i));
      }
    }
    fk.j0 = get(t, "fsw", "j0", fk.j0);
    fk.rho0 = get(t, "fsw", "rho0", fk.rho0);
    const double alpha = get(t, "fsw", "alpha", 0.002);
    const double beta = get(t, "fsw", "beta", 0.002);
    for (auto& g : fk.gains) {
      g.alpha = alpha;
      g.beta = beta;
    }
    cfg.gnc.max_thrust = get(t, "fsw", "max_thrust", cfg.gnc.max_thrust);
    cfg.gnc.stale_limit = static_cast<std::uint32_t>(get<std::int64_t>(t, "fsw", "stale_limit", cfg.gnc.stale_limit));
    cfg.gnc.midpoint_hold = get(t, "fsw", "midpoint_hold", cfg.gnc.midpoint_hold);
    cfg.gnc.rho0_rate = get(t, "fsw", "rho0_rate", cfg.gnc.rho0_rate);
    cfg.gnc.target_rate = get(t, "fsw", "target_rate", cfg.gnc.target_rate);
    if (!std::isfinite(cfg.gnc.rho0_rate) || cfg.gnc.rho0_rate < 0.0 || !std::isfinite(cfg.gnc.target_rate) ||
        cfg.gnc.target_rate < 0.0) {
      std::fprintf(stderr, "fsw: %s: rho0_rate and target_rate must be finite and >= 0\n", config_path.c_str());
      return 2;
    }
    if (const auto* pdt = t["fsw"]["pd"].as_table(); pdt != nullptr) {  // [fsw.pd], Eq. (89)
      auto& p = cfg.gnc.pd;
      p.enabled = (*pdt)["enabled"].value_or(p.enabled);
      p.gains.kd = (*pdt)["kd"].value_or(p.gains.kd);
      p.gains.kp = (*pdt)["kp"].value_or(p.gains.kp);
      if (!std::isfinite(p.gains.kd) || !std::isfinite(p.gains.kp) || p.gains.kd < 0.0 || p.gains.kp < 0.0) {
        std::fprintf(stderr, "fsw: %s: invalid [fsw.pd] gains\n", config_path.c_str());
        return 2;
      }
    }
    if (app.count("--mode") == 0) {
      mode = get(t, "fsw", "mode", mode);
    }
    if (t["reconfiguration"].is_table()) {
      // Two-thruster reconfiguration (Yoshimura 2018): the plan is computed in init().
      auto& rc = cfg.gnc.reconfig;
      rc.enabled = true;
      rc.omega = get(t, "reconfiguration", "omega", rc.omega);
      rc.x_i = get(t, "reconfiguration", "x_initial", rc.x_i);
      rc.y_i = get(t, "reconfiguration", "y_initial", rc.y_i);
      rc.a_final = get(t, "reconfiguration", "a_final", rc.a_final);
      rc.psi_offset = get(t, "reconfiguration", "psi_offset_deg", 0.0) * std::numbers::pi / 180.0;
      rc.t0 = get(t, "reconfiguration", "t0", rc.t0);
      rc.tf = get(t, "reconfiguration", "tf", rc.tf);
      rc.vehicle.mass = get(t, "vehicle", "mass", rc.vehicle.mass);
      rc.vehicle.jz = get(t, "vehicle", "jz", rc.vehicle.jz);
      rc.vehicle.beta1 = get(t, "vehicle", "beta1", rc.vehicle.beta1);
      rc.vehicle.beta2 = get(t, "vehicle", "beta2", rc.vehicle.beta2);
      rc.step.gains.k_angle = get(t, "fsw", "k_angle", rc.step.gains.k_angle);
      rc.step.gains.k_rate = get(t, "fsw", "k_rate", rc.step.gains.k_rate);
      rc.step.torque_margin = get(t, "fsw", "torque_margin", rc.step.torque_margin);
      rc.max_thrust = get(t, "fsw", "max_thrust", rc.max_thrust);
      const double vals[] = {rc.omega, rc.x_i, rc.y_i, rc.a_final, rc.psi_offset, rc.t0, rc.tf,
                             rc.vehicle.mass, rc.vehicle.jz, rc.vehicle.beta1, rc.vehicle.beta2,
                             rc.step.gains.k_angle, rc.step.gains.k_rate, rc.step.torque_margin,
                             rc.max_thrust};
      bool ok = rc.omega > 0.0 && rc.a_final > 0.0 && rc.t0 >= 0.0 && rc.tf > rc.t0 &&
                rc.vehicle.mass > 0.0 && rc.vehicle.jz > 0.0 && rc.vehicle.beta1 > 0.0 &&
                rc.vehicle.beta2 < 0.0 && rc.step.gains.k_angle > 0.0 && rc.step.gains.k_rate > 0.0 &&
                rc.step.torque_margin > 0.0 && rc.step.torque_margin <= 1.0 && rc.max_thrust > 0.0 &&
                rc.max_thrust <= 0.016777215;
      for (double v : vals) ok = ok && std::isfinite(v);
      if (!ok) {
        std::fprintf(stderr, "fsw: %s: invalid [reconfiguration]/[vehicle]/[fsw] values\n", config_path.c_str());
        return 2;
      }
    }
    const double rate_hz = get(t, "fsw", "rate_hz", 10.0);
    cfg.base_period_ns = static_cast<std::int64_t>(1e9 / rate_hz);
  } else {
    for (auto& g : fk.gains) {
      g.alpha = 0.002;
      g.beta = 0.002;
    }
  }
  if (pd >= 0) {
    cfg.gnc.pd.enabled = pd == 1;
  }
  if (mode != "standby" && mode != "keep" && mode != "reconfig") {
    std::fprintf(stderr, "fsw: unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  if (mode == "reconfig" && !cfg.gnc.reconfig.enabled) {
    std::fprintf(stderr, "fsw: --mode reconfig needs a scenario with a [reconfiguration] table\n");
    return 2;
  }
  cfg.gnc.initial_mode = mode == "keep"       ? fsw::executive::Mode::kKeep
                         : mode == "reconfig" ? fsw::executive::Mode::kReconfig
                                              : fsw::executive::Mode::kStandby;
  cfg.max_ticks = max_ticks;
  cfg.event_log = quiet ? nullptr : stderr;
  cfg.ground_telemetry_every = telemetry_every;

  fsw::io::LcmBus bus;
  fsw::io::LcmBus bus_out_separate;
  if (!bus.open(lcm_url.c_str())) {
    std::fprintf(stderr, "fsw: cannot open LCM '%s' (only ttl=0 udpm or memq are accepted)\n", lcm_url.c_str());
    return 2;
  }
  fsw::io::LcmBus* bus_out = &bus;
  if (lcm_url_out != lcm_url) {
    if (!bus_out_separate.open(lcm_url_out.c_str())) {
      std::fprintf(stderr, "fsw: cannot open LCM '%s' (only ttl=0 udpm or memq are accepted)\n", lcm_url_out.c_str());
      return 2;
    }
    bus_out = &bus_out_separate;
  }
  std::unique_ptr<fsw::io::CanTransport> transport;
  if (can == "lcm") {
    auto t = std::make_unique<fsw::io::LcmCanTransport>(bus_out, "CAN0", 1);
    if (!t->start(/*receive=*/false)) {
      std::fprintf(stderr, "fsw: cannot subscribe the LCM CAN channel\n");
      return 2;
    }
    transport = std::move(t);
  } else {
    auto t = std::make_unique<fsw::io::SocketCanTransport>();
    const fsw::io::OpenStatus s = t->open(can.c_str());
    if (s != fsw::io::OpenStatus::kOk) {
      std::fprintf(stderr, "fsw: cannot open CAN '%s': %s (use --can lcm on kernels without CAN)\n",
                   can.c_str(), fsw::io::to_string(s));
      return 3;
    }
    transport = std::move(t);
  }

  // The bridge's participant and thread are created here, before the control loop starts.
  fsw::io::dds::BridgeConfig bridge_cfg{};
  bridge_cfg.spacecraft_id = spacecraft_id;
  fsw::io::dds::DdsBridge bridge(bridge_cfg);
  fsw::io::dds::DdsGroundPort ground_port(&bridge);
  if (ground) {
    if (!bridge.start()) {
      std::fprintf(stderr, "fsw: cannot start the DDS bridge (check CYCLONEDDS_URI)\n");
      return 2;
    }
    cfg.ground = &ground_port;
  }

  fsw::executive::Executive exec(&bus, bus_out, transport.get(), cfg);
  if (!exec.init()) {
    std::fprintf(stderr, "fsw: executive initialisation failed\n");
    return 2;
  }
  g_exec = &exec;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!quiet) {
    std::fprintf(stderr, "fsw: up, mode %s, CAN %s, LCM %s, %.1f Hz\n",
                 fsw::executive::to_string(exec.gnc().modes().mode()), can.c_str(), lcm_url.c_str(),
                 1e9 / static_cast<double>(cfg.base_period_ns));
  }
  int rc = 0;
  std::thread gnc([&exec, &rc] { rc = exec.run(); });
  pthread_setname_np(gnc.native_handle(), "gnc");
  gnc.join();
  g_exec = nullptr;
  if (ground) {
    char text[120];
    std::snprintf(text, sizeof text, "fsw: run ended after %llu ticks, mode %s",
                  static_cast<unsigned long long>(exec.counters().ticks),
                  fsw::executive::to_string(exec.gnc().modes().mode()));
    (void)bridge.push_event(fsw::io::dds::Severity::kInfo, exec.last_output().t, text);
    bridge.stop();  // drains what is queued, then deletes the participant
    const auto bc = bridge.counters();
    std::fprintf(stderr,
                 "fsw: ground: telemetry written=%llu dropped=%llu events written=%llu dropped=%llu "
                 "commands received=%llu accepted=%u rejected=%u malformed=%llu\n",
                 static_cast<unsigned long long>(bc.telemetry_written),
                 static_cast<unsigned long long>(bc.telemetry_dropped),
                 static_cast<unsigned long long>(bc.events_written),
                 static_cast<unsigned long long>(bc.events_dropped),
                 static_cast<unsigned long long>(bc.commands_received), exec.counters().commands_accepted,
                 exec.counters().commands_rejected, static_cast<unsigned long long>(bc.commands_malformed));
  }

  const auto& c = exec.gnc().counters();
  const auto& sch = exec.scheduler();
  std::fprintf(stderr,
               "fsw: done: ticks=%llu mode=%s accepted=%u rejected=%u stale=%u gnc_failures=%u "
               "saturations=%u can_tx_errors=%u overruns=%llu slips=%llu gnc_max_us=%.1f\n",
               static_cast<unsigned long long>(exec.counters().ticks),
               fsw::executive::to_string(exec.gnc().modes().mode()), c.sensor_accepted,
               c.sensor_rejected_total(), c.stale_ticks, c.gnc_failures, c.saturations,
               exec.counters().can_tx_errors, static_cast<unsigned long long>(sch.total_overruns()),
               static_cast<unsigned long long>(sch.slips()),
               static_cast<double>(sch.stats(0).max_ns) / 1e3);
  return rc;
}
