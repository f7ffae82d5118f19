// sim: the SIL plant process. Propagates the leader and the follower (sim/plant), publishes
// sensor packets over LCM, reads the thruster command frames from the CAN bus (SocketCAN or the
// LCM-carried loopback bus), and holds them over the step. Lockstep by default: step k is
// advanced only when step k's command set has arrived (bounded wait; a miss applies zero thrust
// and is counted). Writes an LCM log (lcm-logplayer readable; timestamps are simulation time so
// that the same seed and configuration give a bit-identical log), a JSON summary (deterministic)
// and a JSON timing report (wall-clock: real-time factor, cycle latency).
#include <lcm/eventlog.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "config/scenario.hpp"
#include "gnc/attitude/quaternion.hpp"
#include "io/can_codec.hpp"
#include "io/lcm_bus.hpp"
#include "io/transport_factory.hpp"
#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "gnc/reconfiguration/hcw.hpp"
#include "plant/plant.hpp"
#include "plant/reconfig_plant.hpp"
#include "reference/cho2013_scenario.hpp"

extern "C" {
#include "formation_can_frame_t.h"
#include "formation_fsw_status_t.h"
#include "formation_sensor_t.h"
}

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

using Clock = std::chrono::steady_clock;
// sim listens to the CAN frames over LCM as node 2 (the fsw sends as node 1).
constexpr fsw::io::LcmCanEndpoint kLcmCanEndpoint{2, true, nullptr};
namespace bus = fsw::interfaces::can;

struct SilConfig {
  bool reconfig = false;  // [scenario].kind = "reconfiguration" (Yoshimura 2018)
  fsw::sim::ReconfigPlantConfig rplant{};
  fsw::sim::ReconfigScenario rscenario{};
  std::string paper_path;
  double rate_hz = 10.0;
  double duration_periods = 2.0;
  int substeps = 10;
  int step_timeout_ms = 2000;
  int max_missed = 20;
  bool disturbance = false;
  std::uint64_t seed = 1;
  bool noise = false;
  double pos_sigma = 0.03, vel_sigma = 0.0025, att_sigma = 1e-5, rate_sigma = 1e-7;
  double max_thrust = 0.01;
};

fsw::sim::ReconfigPlantConfig reconfig_plant_config(const fsw::config::SilScenario& f) {
  fsw::sim::ReconfigPlantConfig p;
  p.omega = f.reconfiguration->omega;
  p.mu = f.reconfiguration->mu;
  p.mass = f.vehicle->mass;
  p.jz = f.vehicle->jz;
  p.beta1 = f.vehicle->beta1;
  p.beta2 = f.vehicle->beta2;
  p.max_thrust = f.thrusters.max_thrust;
  p.substeps = f.sil.substeps;
  return p;
}

fsw::sim::ReconfigScenario reconfig_scenario(const fsw::config::ReconfigurationTable& r) {
  fsw::sim::ReconfigScenario sc;
  sc.x_i = r.x_initial;
  sc.y_i = r.y_initial;
  sc.a_final = r.a_final;
  sc.psi_offset = r.psi_offset_deg * std::numbers::pi / 180.0;
  sc.t0 = r.t0;
  sc.tf = r.tf;
  return sc;
}

// The scenario file (checked by fsw/config) mapped onto the sim's configuration.
SilConfig load_sil(const std::string& path) {
  const fsw::config::SilScenario f = fsw::config::load_sil_scenario(path);
  SilConfig c;
  c.reconfig = f.scenario.is_reconfiguration();
  if (c.reconfig) {
    c.rplant = reconfig_plant_config(f);
    c.rscenario = reconfig_scenario(*f.reconfiguration);
  }
  c.paper_path = f.paper_path();
  c.rate_hz = f.sil.rate_hz;
  c.duration_periods = f.sil.duration_periods;
  c.substeps = f.sil.substeps;
  c.step_timeout_ms = f.sil.step_timeout_ms;
  c.max_missed = f.sil.max_consecutive_missed;
  c.disturbance = f.sil.disturbance;
  c.seed = f.sil.seed;
  c.noise = f.sensors.noise;
  c.pos_sigma = f.sensors.position_sigma;
  c.vel_sigma = f.sensors.velocity_sigma;
  c.att_sigma = f.sensors.attitude_sigma;
  c.rate_sigma = f.sensors.rate_sigma;
  c.max_thrust = f.thrusters.max_thrust;
  return c;
}

class LogWriter {
 public:
  bool open(const std::string& path) {
    if (path.empty()) return true;
    log_ = lcm_eventlog_create(path.c_str(), "w");
    return log_ != nullptr;
  }
  ~LogWriter() { close(); }
  void close() {
    if (log_ != nullptr) {
      lcm_eventlog_destroy(log_);
      log_ = nullptr;
    }
  }
  template <typename T>
  void write(const char* channel, double t, const T& msg, int (*encode)(void*, int, int, const T*),
             int (*size)(const T*)) {
    if (log_ == nullptr) return;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(size(&msg)));
    const int n = encode(buf.data(), 0, static_cast<int>(buf.size()), &msg);
    if (n < 0) return;
    lcm_eventlog_event_t ev{};
    ev.eventnum = n_++;
    ev.timestamp = static_cast<std::int64_t>(std::llround(t * 1e6));
    ev.channellen = static_cast<std::int32_t>(std::strlen(channel));
    ev.datalen = n;
    ev.channel = const_cast<char*>(channel);
    ev.data = buf.data();
    (void)lcm_eventlog_write_event(log_, &ev);
  }
  // Called once per step: what is recorded stays readable if we are killed.
  void flush() {
    if (log_ != nullptr) std::fflush(log_->f);
  }

 private:
  lcm_eventlog_t* log_ = nullptr;
  std::int64_t n_ = 0;
};

struct ErrStats {
  double max = 0.0, last5_max = 0.0, final = 0.0;
  void add(double v, bool in_last5) {
    const double a = std::fabs(v);
    max = std::max(max, a);
    if (in_last5) last5_max = std::max(last5_max, a);
    final = v;
  }
  nlohmann::json json() const { return {{"final", final}, {"max_abs", max}, {"max_abs_last_5pct", last5_max}}; }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(static_cast<double>(v.size() - 1),
                                                           std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sim: SIL plant for the formation-flying flight software"};
  std::string scenario_path;
  std::string can = "vcan0";
  std::string lcm_url = fsw::io::kDefaultLcmUrl;       // sensor packets out (the fsw's input)
  std::string lcm_url_in = fsw::io::kDefaultFswOutUrl;  // fsw status and CAN-over-LCM in
  std::string log_path, summary_path, timing_path;
  double duration_periods = -1.0;
  std::int64_t max_steps = -1;
  double start_t = -1.0;
  double realtime = 0.0;
  int noise = -1;
  int disturbance = -1;
  bool quiet = false;
  double wait_fsw_s = 10.0;
  int step_timeout_ms = -1;
  app.add_option("-s,--scenario", scenario_path, "SIL scenario TOML (e.g. sim/scenarios/cho2013_sil.toml)")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--can", can, "CAN interface (SocketCAN, e.g. vcan0) or 'lcm' for the loopback transport");
  app.add_option("--lcm-url", lcm_url, "LCM URL the sensor packets go to (udpm with ttl=0, or memq)");
  app.add_option("--lcm-url-fsw", lcm_url_in, "LCM URL the fsw's status and CAN-over-LCM frames come from");
  app.add_option("--log", log_path, "write an LCM event log here");
  app.add_option("--summary", summary_path, "write the JSON summary here");
  app.add_option("--timing", timing_path, "write the JSON timing report here");
  app.add_option("--duration-periods", duration_periods, "override [sil].duration_periods");
  app.add_option("--max-steps", max_steps, "stop after this many steps (tests)");
  app.add_option("--start-t", start_t,
                 "reconfiguration only: start the run at this time before [reconfiguration].t0, the follower "
                 "coasting and its attitude inertially fixed on the planned start direction (for a "
                 "reconfiguration started by telecommand)");
  app.add_option("--realtime", realtime, "free-running at this multiple of real time (0: lockstep)");
  app.add_option("--noise", noise, "override [sensors].noise (0/1)");
  app.add_option("--disturbance", disturbance, "override [sil].disturbance (0/1)");
  app.add_option("--step-timeout-ms", step_timeout_ms, "override [sil].step_timeout_ms");
  app.add_option("--wait-fsw", wait_fsw_s, "before step 0, wait up to this long (s) for the fsw heartbeat (0: do not wait)");
  app.add_flag("-q,--quiet", quiet, "no progress lines");
  CLI11_PARSE(app, argc, argv);

  SilConfig sil;
  fsw::sim::Cho2013Scenario paper;
  try {
    sil = load_sil(scenario_path);
    if (!sil.reconfig) paper = fsw::sim::load_cho2013_scenario(sil.paper_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim: %s\n", e.what());
    return 2;
  }
  if (duration_periods > 0.0) sil.duration_periods = duration_periods;
  if (noise >= 0) sil.noise = noise != 0;
  if (disturbance >= 0) sil.disturbance = disturbance != 0;
  if (step_timeout_ms > 0) sil.step_timeout_ms = step_timeout_ms;

  const double dt = 1.0 / sil.rate_hz;
  const double period = sil.reconfig ? 2.0 * std::numbers::pi / sil.rplant.omega : paper.period();
  auto n_steps = static_cast<std::int64_t>(std::llround(sil.duration_periods * period / dt));
  // Reconfiguration: the run is the manoeuvre [t0, tf]; steps are numbered from t = 0 of the
  // paper (theta = Omega t), so the first packet is step round(t0 / dt).
  std::int64_t k0 = 0;
  if (sil.reconfig) {
    k0 = static_cast<std::int64_t>(std::llround(sil.rscenario.t0 / dt));
    if (std::fabs(static_cast<double>(k0) * dt - sil.rscenario.t0) > 1e-9 * (1.0 + sil.rscenario.t0)) {
      std::fprintf(stderr, "sim: t0 = %.6f s is not a multiple of the step %.6f s\n", sil.rscenario.t0, dt);
      return 2;
    }
    if (start_t >= 0.0) {
      if (!(start_t < sil.rscenario.t0)) {
        std::fprintf(stderr, "sim: --start-t %.3f must be before t0 = %.3f s\n", start_t, sil.rscenario.t0);
        return 2;
      }
      k0 = static_cast<std::int64_t>(std::llround(start_t / dt));
    }
    n_steps = static_cast<std::int64_t>(std::llround(sil.rscenario.tf / dt)) - k0;
  }
  if (max_steps >= 0) n_steps = std::min(n_steps, max_steps);
  const std::int64_t last5_start = n_steps - n_steps / 20;

  fsw::sim::InitialConditions ic{fsw::gnc::Vec3::Zero(), fsw::gnc::Vec3::Zero(), fsw::gnc::Vec3::Zero(),
                                 fsw::gnc::Vec3::Zero(), fsw::gnc::Vec3::Zero(), fsw::gnc::Vec3::Zero(),
                                 fsw::gnc::Vec4(1, 0, 0, 0), fsw::gnc::Vec4::Zero()};
  if (!sil.reconfig) ic = fsw::sim::initial_conditions(paper);
  fsw::sim::PlantConfig pc;
  pc.earth = paper.earth;
  pc.mass = paper.mass;
  pc.inertia = paper.inertia;
  pc.max_thrust = sil.max_thrust;
  pc.substeps = sil.substeps;
  pc.disturbance = sil.disturbance;
  pc.disturbance_fd = paper.disturbance_fd;
  pc.disturbance_rate = paper.mean_motion();
  fsw::sim::PlantState s0;
  s0.leader_r = ic.leader_r;
  s0.leader_v = ic.leader_v;
  s0.X = ic.X;
  s0.Xd = ic.Xd;
  s0.u = ic.u;
  s0.w = fsw::gnc::body_rate(ic.u, ic.ud);
  std::optional<fsw::sim::Plant> plant_opt;
  std::optional<fsw::sim::ReconfigPlant> rplant;
  fsw::gnc::reconfiguration::AttitudeBound rbound{};
  fsw::gnc::Vec4 rtarget = fsw::gnc::Vec4::Zero();  // planned final state (physical, leader frame)
  if (sil.reconfig) {
    namespace rc = fsw::gnc::reconfiguration;
    fsw::sim::ReconfigState r0;
    rc::MinEnergyPlan plan;
    if (fsw::sim::reconfig_initial_state(sil.rplant, sil.rscenario, &r0, &plan) != fsw::gnc::Status::kOk) {
      std::fprintf(stderr, "sim: the reconfiguration scenario has no plan (initial state)\n");
      return 2;
    }
    const fsw::gnc::Vec4 rel_at_t0 = r0.rel;  // the plan's (and the summary's target's) start state
    const double w = sil.rplant.omega;
    if (start_t >= 0.0) {
      // Back along the coast (Eq. 5) to the start, attitude held inertially: psi_dot = -Omega.
      const rc::ReconfigurationProblem pr = fsw::sim::reconfig_problem(sil.rplant, sil.rscenario);
      const double ts = static_cast<double>(k0) * dt;
      r0.rel = rc::to_physical(rc::hcw_stm(w, ts) * pr.x_initial, w);
      r0.psi = std::remainder(r0.psi + w * (r0.t - ts), 2.0 * std::numbers::pi);
    }
    r0.t = static_cast<double>(k0) * dt;
    rplant.emplace(sil.rplant, r0);
    // The exact attitude bound of the plan (Eq. 36, Newton-refined), for the summary.
    if (rc::attitude_bound(plan, sil.rscenario.psi_offset, rbound) != fsw::gnc::Status::kOk ||
        rc::elliptic_final_state(w, sil.rscenario.t0, rc::to_scaled(rel_at_t0, w), sil.rscenario.tf,
                                 sil.rscenario.a_final, rtarget) != fsw::gnc::Status::kOk) {
      std::fprintf(stderr, "sim: the reconfiguration scenario has no plan\n");
      return 2;
    }
  } else {
    plant_opt.emplace(pc, s0);
  }

  fsw::io::LcmBusPair buses;  // in: fsw status, CAN over LCM; out: sensor packets
  if (!buses.open("sim", lcm_url_in, lcm_url)) return fsw::io::kExitLcmOpenFailed;
  fsw::io::LcmBus& lcm = buses.in();
  fsw::io::LcmBus* out_bus = &buses.out();
  const fsw::io::CanOpenResult can_open = fsw::io::open_can("sim", can, &lcm, kLcmCanEndpoint);
  if (!can_open.transport) return can_open.exit_code;
  fsw::io::CanTransport* const transport = can_open.transport.get();
  const bool socketcan = can_open.socketcan;
  fsw::io::LcmInbox<formation_fsw_status_t, 16> status_in;
  if (!status_in.subscribe(&lcm, "FSW_STATUS", &formation_fsw_status_t_decode,
                           &formation_fsw_status_t_encoded_size)) {
    return 2;
  }
  fsw::io::LcmOutbox<formation_sensor_t> sensor_out(out_bus, "SIL_SENSOR", &formation_sensor_t_encode);
  LogWriter log;
  if (!log.open(log_path)) {
    std::fprintf(stderr, "sim: cannot write log %s\n", log_path.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  std::mt19937_64 rng(sil.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto gauss3 = [&](double sigma) {
    return fsw::gnc::Vec3(sigma * normal(rng), sigma * normal(rng), sigma * normal(rng));
  };

  fsw::io::ThrusterCommandAssembler assembler;
  formation_fsw_status_t last_status{};
  bool have_status = false;
  std::int64_t missed = 0, consecutive_missed = 0, late_sets = 0, heartbeats = 0, limited_steps = 0;
  bool fsw_lost = false, interrupted = false;
  ErrStats e1s, e2s, e3s, e4s;
  double delta_v = 0.0, energy = 0.0, impulse = 0.0;
  // Reconfiguration record: truth attitude (Eq. 36) and orbit size, thrusts on the bus, the raw
  // Eq. (35) thrusts the fsw reports in its status.
  double max_abs_Psi = 0.0, min_cmd_thrust = 1e300, max_cmd_thrust = 0.0, max_other_thrust = 0.0;
  double min_raw_thrust = 1e300;
  std::int64_t raw_samples = 0, reconfig_status_steps = 0;
  std::vector<double> latency_us;
  latency_us.reserve(static_cast<std::size_t>(n_steps + 1));
  std::vector<double> fsw_cycle_us;  // the fsw's own tick time, from its status (compute_ns)
  fsw_cycle_us.reserve(static_cast<std::size_t>(n_steps + 1));

  // Log order per step is canonical -- SIL_SENSOR k, the command frames of step k, FSW_STATUS k --
  // whatever the arrival interleaving, so that a lockstep run's log is reproducible bit for bit.
  std::vector<formation_can_frame_t> step_frames;
  std::vector<formation_fsw_status_t> step_status;
  step_frames.reserve(64);
  step_status.reserve(16);
  auto drain_status = [&]() {
    formation_fsw_status_t st{};
    while (status_in.pop(&st)) {
      last_status = st;
      have_status = true;
      fsw_cycle_us.push_back(static_cast<double>(st.compute_ns) / 1e3);
      st.compute_ns = 0;  // wall-clock fields: zeroed in the log so that it is reproducible
      st.overruns = 0;
      if (static_cast<fsw::interfaces::Mode>(st.mode) == fsw::interfaces::Mode::kReconfig && st.gnc_status == 0 && (st.e1 != 0.0 || st.e2 != 0.0)) {
        // RECONFIG status: e1, e2 are the raw Eq. (35) thrusts (fsw/executive/executive.cpp).
        min_raw_thrust = std::min({min_raw_thrust, st.e1, st.e2});
        ++raw_samples;
      }
      if (static_cast<fsw::interfaces::Mode>(st.mode) == fsw::interfaces::Mode::kReconfig) ++reconfig_status_steps;
      step_status.push_back(st);
    }
  };
  auto flush_step_log = [&](double t) {
    for (const auto& lf : step_frames) {
      log.write("CAN0", t, lf, &formation_can_frame_t_encode, &formation_can_frame_t_encoded_size);
    }
    for (const auto& st : step_status) {
      log.write("FSW_STATUS", t, st, &formation_fsw_status_t_encode, &formation_fsw_status_t_encoded_size);
    }
    step_frames.clear();
    step_status.clear();
    log.flush();
  };

  if (!quiet) {
    std::fprintf(stderr, "sim: %s: %lld steps of %.3f s (%.2f P_L), CAN %s, noise %s, disturbance %s, %s\n",
                 scenario_path.c_str(), static_cast<long long>(n_steps), dt, sil.duration_periods,
                 can.c_str(), sil.noise ? "on" : "off", sil.disturbance ? "on" : "off",
                 realtime > 0.0 ? "free-running" : "lockstep");
  }
  if (wait_fsw_s > 0.0) {
    // Start only once the fsw is on the bus (its housekeeping heartbeat), so that step 0 is not
    // published into the void. Bounded by wait_fsw_s.
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_fsw_s));
    bool alive = false;
    while (!alive && Clock::now() < until && g_stop == 0) {
      fsw::io::CanFrame f{};
      if (transport->receive(&f, 10000) == fsw::io::RxStatus::kFrame) {
        fsw::io::Heartbeat hb{};
        alive = fsw::io::decode_heartbeat(f, &hb) == fsw::io::CodecStatus::kOk;
      }
      if (socketcan) (void)lcm.poll(0);
    }
    formation_fsw_status_t ignored{};
    while (status_in.pop(&ignored)) {
    }
    if (!alive) {
      std::fprintf(stderr, "sim: no fsw heartbeat on the bus within %.1f s: is the fsw running?\n", wait_fsw_s);
      return 4;
    }
  }
  const auto wall0 = Clock::now();
  std::int64_t k = 0;
  int last_pct = -1;
  for (; k <= n_steps; ++k) {
    if (g_stop != 0) {
      interrupted = true;
      break;
    }
    const fsw::sim::PlantState x = rplant ? rplant->eci_state() : plant_opt->state();
    // Truth errors of the state the command for step k will act on.
    fsw::sim::TruthErrors te{};
    if (rplant) {
      max_abs_Psi = std::max(max_abs_Psi, std::fabs(rplant->inertial_attitude(sil.rscenario.psi_offset)));
    } else {
      te = fsw::sim::truth_errors(x, paper.rho0, paper.earth);
      const bool in_last5 = k >= last5_start;
      e1s.add(te.e1, in_last5);
      e2s.add(te.e2, in_last5);
      e3s.add(te.e3_deg, in_last5);
      e4s.add(te.e4, in_last5);
    }

    formation_sensor_t m{};
    m.step = k + k0;
    m.dt = dt;
    m.t = static_cast<double>(m.step) * dt;
    m.flags = k == n_steps ? 1 : 0;
    fsw::gnc::Vec3 X = x.X, Xd = x.Xd;
    fsw::gnc::Vec4 u = x.u;
    fsw::gnc::Vec3 w = x.w;
    if (sil.noise) {
      X += gauss3(sil.pos_sigma);
      Xd += gauss3(sil.vel_sigma);
      u = (u + 0.5 * fsw::gnc::quat_E1(u).transpose() * gauss3(sil.att_sigma)).normalized();
      w += gauss3(sil.rate_sigma);
    }
    const fsw::gnc::Vec4 ud = 0.5 * fsw::gnc::quat_E1(u).transpose() * w;
    for (int i = 0; i < 3; ++i) {
      m.leader_r[i] = x.leader_r(i);
      m.leader_v[i] = x.leader_v(i);
      m.X[i] = X(i);
      m.Xd[i] = Xd(i);
    }
    for (int i = 0; i < 4; ++i) {
      m.u[i] = u(i);
      m.ud[i] = ud(i);
    }
    log.write("SIL_SENSOR", m.t, m, &formation_sensor_t_encode, &formation_sensor_t_encoded_size);

    const auto t_pub = Clock::now();
    if (!sensor_out.publish(m)) {
      std::fprintf(stderr, "sim: LCM publish failed at step %lld\n", static_cast<long long>(k));
    }
    const auto deadline = realtime > 0.0
                              ? wall0 + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>((static_cast<double>(k) + 1.0) * dt / realtime))
                              : t_pub + std::chrono::milliseconds(sil.step_timeout_ms);
    const auto want_seq = static_cast<std::uint8_t>(m.step % bus::kSeqModulo);
    bool complete = false;
    std::array<double, fsw::interfaces::kNumThrusters> thrust{};
    // Bounded wait, until the deadline: for the command set and the status that closes step k.
    auto status_done = [&]() { return have_status && last_status.step == m.step; };
    while (!(complete && status_done()) && Clock::now() < deadline && g_stop == 0) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now()).count();
      fsw::io::CanFrame f{};
      const auto rs = transport->receive(&f, std::min<std::int64_t>(left, socketcan ? 200 : 2000));
      if (socketcan) (void)lcm.poll(0);
      drain_status();
      if (rs != fsw::io::RxStatus::kFrame) continue;
      formation_can_frame_t lf{};
      lf.utime = static_cast<std::int64_t>(std::llround(m.t * 1e6));
      lf.source = 1;
      lf.id = static_cast<std::int32_t>(f.id);
      lf.dlc = static_cast<std::int8_t>(f.dlc);
      std::memcpy(lf.data, f.data.data(), 8);
      if (f.id == bus::kHeartbeatId) {
        ++heartbeats;  // not logged: when they fall relative to steps depends on start-up timing
        continue;
      }
      step_frames.push_back(lf);
      if (assembler.accept(f) == fsw::io::ThrusterCommandAssembler::Result::kComplete) {
        if (assembler.command().seq == want_seq) {
          complete = true;
          thrust = assembler.command().thrust_n;
          latency_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t_pub).count());
        } else {
          ++late_sets;
        }
      }
    }
    flush_step_log(m.t);
    if (k == n_steps) {
      break;  // last packet (flagged): its command is not applied
    }
    if (!complete) {
      ++missed;
      ++consecutive_missed;
      thrust.fill(0.0);
      if (consecutive_missed >= sil.max_missed) {
        fsw_lost = true;
        std::fprintf(stderr, "sim: no command from the fsw for %lld consecutive steps (step %lld): fsw lost, stopping\n",
                     static_cast<long long>(consecutive_missed), static_cast<long long>(k));
        break;
      }
    } else {
      consecutive_missed = 0;
    }
    if (realtime > 0.0) std::this_thread::sleep_until(deadline);
    fsw::sim::StepUse use{};
    if (rplant) {
      double other = 0.0;
      const fsw::sim::ReconfigStepUse ru = rplant->advance(dt, thrust, &other);
      use.delta_v = ru.delta_v;
      use.energy = ru.energy;
      use.impulse = ru.impulse;
      use.limited = ru.limited;
      if (complete) {
        const double f1 = thrust[fsw::interfaces::kReconfigSlotF1];
        const double f2 = thrust[fsw::interfaces::kReconfigSlotF2];
        min_cmd_thrust = std::min({min_cmd_thrust, f1, f2});
        max_cmd_thrust = std::max({max_cmd_thrust, f1, f2});
        max_other_thrust = std::max(max_other_thrust, other);
      }
    } else {
      use = plant_opt->advance(dt, thrust);
    }
    delta_v += use.delta_v;
    energy += use.energy;
    impulse += use.impulse;
    limited_steps += use.limited ? 1 : 0;

    const int pct = static_cast<int>(100 * k / std::max<std::int64_t>(1, n_steps));
    if (!quiet && pct / 5 != last_pct / 5 && rplant) {
      last_pct = pct;
      const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
      std::fprintf(stderr, "sim: [%3d%%] t=%8.1f s  a=%9.3f m  Psi=%+7.3f deg  missed=%lld  rtf=%.0fx\n",
                   pct, m.t, rplant->orbit_size(), rplant->inertial_attitude(sil.rscenario.psi_offset) * 180.0 / std::numbers::pi,
                   static_cast<long long>(missed), wall > 0 ? (m.t - sil.rscenario.t0) / wall : 0.0);
    } else if (!quiet && pct / 5 != last_pct / 5) {
      last_pct = pct;
      const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
      std::fprintf(stderr, "sim: [%3d%%] t=%8.1f s  e1=%+.3e m  e2=%+.3e m  e3=%.3e deg  missed=%lld  rtf=%.0fx\n",
                   pct, m.t, te.e1, te.e2, te.e3_deg, static_cast<long long>(missed),
                   wall > 0 ? m.t / wall : 0.0);
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  const double sim_s = rplant ? rplant->state().t - static_cast<double>(k0) * dt : plant_opt->state().t;
  log.close();

  nlohmann::json summary;
  summary["scenario"] = scenario_path;
  summary["transport"] = can == "lcm" ? "lcm-loopback" : "socketcan:" + can;
  summary["mode"] = realtime > 0.0 ? "free-running" : "lockstep";
  summary["rate_hz"] = sil.rate_hz;
  summary["steps_planned"] = n_steps;
  summary["steps_done"] = k;
  summary["sim_time_s"] = sim_s;
  summary["period_s"] = period;
  summary["noise"] = sil.noise;
  summary["disturbance"] = sil.disturbance;
  summary["seed"] = sil.seed;
  if (!rplant) {
    summary["errors"] = {{"e1_m", e1s.json()}, {"e2_m", e2s.json()}, {"e3_deg", e3s.json()}, {"e4", e4s.json()}};
  }
  summary["thrust"] = {{"delta_v_m_s", delta_v}, {"energy_m2_s3", energy}, {"impulse_N_s", impulse},
                       {"limited_steps", limited_steps}};
  if (rplant) {
    constexpr double kDeg = 180.0 / std::numbers::pi;
    const fsw::gnc::Vec4& rel = rplant->state().rel;
    const double w = sil.rplant.omega;
    const fsw::gnc::Vec4 tgt = fsw::gnc::reconfiguration::to_physical(rtarget, w);
    const fsw::gnc::Vec4 de = rel - tgt;
    const double final_err = std::sqrt(de(0) * de(0) + de(1) * de(1) + de(2) * de(2) / (w * w) + de(3) * de(3) / (w * w));
    summary["reconfiguration"] = {
        {"t0_s", sil.rscenario.t0}, {"tf_s", sil.rscenario.tf}, {"t_end_s", rplant->state().t},
        {"a_final_target_m", sil.rscenario.a_final}, {"final_a_m", rplant->orbit_size()},
        {"final_state_m", {rel(0), rel(1), rel(2), rel(3)}},
        {"target_state_m", {tgt(0), tgt(1), tgt(2), tgt(3)}},
        {"final_state_error_m", final_err},
        {"max_abs_Psi_deg", max_abs_Psi * kDeg},
        {"final_Psi_deg", rplant->inertial_attitude(sil.rscenario.psi_offset) * kDeg},
        {"bound_exact_deg", rbound.exact * kDeg}, {"bound_estimated_deg", rbound.estimated * kDeg},
        {"min_commanded_thrust_N", min_cmd_thrust > 1e299 ? 0.0 : min_cmd_thrust},
        {"max_commanded_thrust_N", max_cmd_thrust},
        {"max_other_thrusters_N", max_other_thrust},
        {"min_requested_thrust_N", min_raw_thrust > 1e299 ? 0.0 : min_raw_thrust},
        {"requested_thrust_samples", raw_samples},
        {"reconfig_status_steps", reconfig_status_steps}};
  }
  summary["missed_steps"] = missed;
  summary["late_command_sets"] = late_sets;
  summary["can_frames_rejected"] = assembler.counters().frames_rejected;
  summary["fsw_lost"] = fsw_lost;
  summary["interrupted"] = interrupted;
  if (have_status) {
    summary["fsw_last_status"] = {{"step", last_status.step}, {"mode", last_status.mode},
                                  {"sensor_accepted", last_status.sensor_accepted},
                                  {"sensor_rejected", last_status.sensor_rejected},
                                  {"gnc_failures", last_status.gnc_failures},
                                  {"saturations", last_status.saturations},
                                  {"can_tx_errors", last_status.can_tx_errors},
                                  {"mode_changes", last_status.mode_changes},
                                  {"e1_m", last_status.e1}, {"e2_m", last_status.e2},
                                  {"e3_deg", last_status.e3_deg}, {"e4", last_status.e4}};
  }
  nlohmann::json timing;
  timing["wall_time_s"] = wall_s;
  timing["heartbeats"] = heartbeats;
  timing["real_time_factor"] = wall_s > 0 ? sim_s / wall_s : 0.0;
  timing["cycle_latency_us"] = {{"what", "sensor packet published -> last command frame received (plant side)"},
                                {"samples", latency_us.size()},
                                {"p50", percentile(latency_us, 0.50)},
                                {"p99", percentile(latency_us, 0.99)},
                                {"max", latency_us.empty() ? 0.0 : *std::max_element(latency_us.begin(), latency_us.end())}};
  if (have_status) timing["fsw_last_compute_ns"] = last_status.compute_ns;
  timing["fsw_cycle_us"] = {{"what", "fsw tick start -> status published: inputs, GNC, CAN frames, ground telemetry (fsw side)"},
                            {"samples", fsw_cycle_us.size()},
                            {"p50", percentile(fsw_cycle_us, 0.50)},
                            {"p99", percentile(fsw_cycle_us, 0.99)},
                            {"max", fsw_cycle_us.empty() ? 0.0 : *std::max_element(fsw_cycle_us.begin(), fsw_cycle_us.end())}};
  const std::string s_txt = summary.dump(2);
  if (!summary_path.empty()) std::ofstream(summary_path) << s_txt << "\n";
  if (!timing_path.empty()) std::ofstream(timing_path) << timing.dump(2) << "\n";
  if (!quiet && rplant) {
    std::fprintf(stderr,
                 "sim: done: %lld/%lld steps, sim %.1f s in %.2f s wall (rtf %.0fx), missed %lld, fsw_lost %s\n"
                 "sim: final orbit size %.4f m (target %.1f m), max |Psi| %.4f deg (exact bound %.4f deg)\n"
                 "sim: thrust on the bus %.3e..%.3e N, raw Eq. 35 min %.3e N; latency p50 %.1f us, p99 %.1f us\n",
                 static_cast<long long>(k), static_cast<long long>(n_steps), sim_s, wall_s,
                 wall_s > 0 ? sim_s / wall_s : 0.0, static_cast<long long>(missed), fsw_lost ? "yes" : "no",
                 rplant->orbit_size(), sil.rscenario.a_final, max_abs_Psi * 180.0 / std::numbers::pi,
                 rbound.exact * 180.0 / std::numbers::pi, min_cmd_thrust > 1e299 ? 0.0 : min_cmd_thrust,
                 max_cmd_thrust, min_raw_thrust > 1e299 ? 0.0 : min_raw_thrust, percentile(latency_us, 0.5),
                 percentile(latency_us, 0.99));
  } else if (!quiet) {
    std::fprintf(stderr,
                 "sim: done: %lld/%lld steps, sim %.1f s in %.2f s wall (rtf %.0fx), missed %lld, fsw_lost %s\n"
                 "sim: errors over the last 5%%: |e1| <= %.3e m, |e2| <= %.3e m, e3 <= %.3e deg, |e4| <= %.1e\n"
                 "sim: latency p50 %.1f us, p99 %.1f us; delta-v %.4f m/s\n",
                 static_cast<long long>(k), static_cast<long long>(n_steps), sim_s, wall_s,
                 wall_s > 0 ? sim_s / wall_s : 0.0, static_cast<long long>(missed), fsw_lost ? "yes" : "no",
                 e1s.last5_max, e2s.last5_max, e3s.last5_max, e4s.last5_max, percentile(latency_us, 0.5),
                 percentile(latency_us, 0.99), delta_v);
  }
  if (fsw_lost) return 4;
  if (interrupted) return 5;
  return 0;
}
