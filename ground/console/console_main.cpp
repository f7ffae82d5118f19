// ground-console: the operator's terminal dashboard for the formation flight software, over DDS.
// Interactive (ncurses) by default; --headless for scripts, tests and hosts without a terminal.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "console/console.hpp"
#include "console/dashboard.hpp"
#include "console/format.hpp"
#include "console/points.hpp"
#include "io/dds/link_security.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

struct ScriptAction {
  double at_s;
  std::string line;
  bool mission_time = false;  // at_s is the flight's mission time t, not seconds since the first sample
  bool done = false;
};

nlohmann::json summary(const ground::Console& c, double rate_hz) {
  namespace fd = fsw::io::dds;
  nlohmann::json j;
  j["telemetry_count"] = c.telemetry_count();
  j["telemetry_gaps"] = c.telemetry_gaps();
  j["telemetry_rate_hz"] = rate_hz;
  j["event_count"] = c.event_count();
  j["events"] = c.event_texts();  // the newest Console::kKeepEvents
  j["events_dropped"] = c.events_dropped();
  const auto& lat = c.latency();
  j["latency_us"] = {{"n", lat.count()},
                     {"p50", lat.percentile(50) / 1e3},
                     {"p99", lat.percentile(99) / 1e3},
                     {"max", lat.percentile(100) / 1e3}};
  nlohmann::json cmds = nlohmann::json::array();
  for (const auto& [id, r] : c.verification().records()) {
    nlohmann::json s = nlohmann::json::array();
    for (const auto st : r.stages) s.push_back(fd::to_string(st));
    cmds.push_back({{"id", id}, {"text", r.text}, {"stages", s}, {"reason", r.reason}, {"final", r.final}});
  }
  j["commands"] = cmds;  // outstanding, and the last VerificationTracker::kKeepCompleted completed
  j["commands_dropped"] = c.verification().completed_dropped();
  j["read_only"] = const_cast<ground::Console&>(c).link().read_only();
  // Samples and acks not taken as real (see docs/ground.md, "Forged samples and acks").
  nlohmann::json tr = {{"total", c.telemetry_rejected_total()}};
  for (int r = 1; r < static_cast<int>(ground::TelemetryRejection::kCount); ++r) {
    const auto k = static_cast<ground::TelemetryRejection>(r);
    tr[ground::to_string(k)] = c.telemetry_rejected(k);
  }
  j["telemetry_rejected"] = tr;
  j["telemetry_resyncs"] = c.telemetry_resyncs();
  nlohmann::json ar = {{"total", c.verification().rejected_total()}};
  for (int r = 1; r < static_cast<int>(ground::AckRejection::kCount); ++r) {
    const auto k = static_cast<ground::AckRejection>(r);
    ar[ground::to_string(k)] = c.verification().rejected(k);
  }
  j["acks_rejected"] = ar;
  nlohmann::json lim = nlohmann::json::array();
  const auto& m = const_cast<ground::Console&>(c).limits();
  for (std::size_t i = 0; i < m.defs().size(); ++i) {
    const auto& s = m.status()[i];
    lim.push_back({{"point", m.defs()[i].point}, {"current", ground::to_string(s.current)},
                   {"latched", ground::to_string(s.latched)}, {"value", s.value}});
  }
  j["limits"] = lim;
  const auto& rec = const_cast<ground::Console&>(c).recorder();
  if (rec.is_open()) {
    j["recording"] = {{"rows", rec.rows()}, {"rows_lost", rec.rows_lost()}, {"failed", rec.failed()},
                      {"error", rec.error()}};
  }
  if (c.latest()) {
    nlohmann::json last;
    for (const auto& p : ground::telemetry_points()) last[p.name] = p.get(*c.latest());
    j["last"] = last;
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ground-console: live telemetry, limits, events and telecommands over DDS"};
  ground::Console::Options opt;
  std::string record_path, limits_path, summary_path;
  bool headless = false;
  double duration = 0.0;
  std::uint32_t domain = 0xFFFFFFFFu;
  std::vector<std::string> at;
  app.add_option("--record", record_path, "write every telemetry sample, event and ack to this CSV file");
  app.add_option("--limits", limits_path, "limits file (TOML, [limits.<point>] tables)")->check(CLI::ExistingFile);
  app.add_flag("--headless", headless, "no dashboard: log lines on stdout");
  app.add_option("--duration", duration, "stop after this many seconds (0: until quit/SIGINT)")->check(CLI::NonNegativeNumber);
  app.add_option("--spacecraft", opt.spacecraft_id, "spacecraft id to follow");
  app.add_option("--domain", domain, "DDS domain id (default: CYCLONEDDS_URI / 0)");
  app.add_option("--stale", opt.stale_s, "seconds without telemetry before values are marked stale");
  app.add_option("--command-timeout", opt.command_timeout_s, "seconds before a command without final stage times out");
  app.add_option("--at", at, "scripted command 'SECONDS COMMAND...' (seconds after the first telemetry sample); repeatable");
  std::vector<std::string> at_t;
  app.add_option("--at-t", at_t, "scripted command 'T COMMAND...' sent once the telemetry's mission time reaches T s; repeatable");
  app.add_option("--summary", summary_path, "write a JSON summary here at exit");
  std::string key_file, seq_file;
  std::uint32_t key_id = 0;
  app.add_option("--command-key", key_file, "telecommand key file (make-credentials, mode 0600): commands are signed");
  app.add_option("--key-id", key_id, "key id in that file (default: its first key)");
  app.add_option("--command-seq", seq_file, "where the command sequence counter is kept (default: KEYFILE.seq)");
  app.add_flag("--insecure", opt.insecure, "send telecommands unauthenticated (only an fsw run --insecure takes them)");
  bool insecure_transport = false;
  app.add_flag("--insecure-transport", insecure_transport, "run without DDS Security (commands still signed)");
  CLI11_PARSE(app, argc, argv);
  {  // Secure mode fails closed: no DDS participant without a usable DDS Security configuration.
    bool secured = false;
    std::string crl, why;
    if (!fsw::io::dds::transport_allowed(opt.insecure || insecure_transport, &secured, &crl, &why)) {
      std::fprintf(stderr, "ground-console: %s\n", why.c_str());
      return 2;
    }
    if (!secured) std::fprintf(stderr, "ground-console: WARNING: transport without DDS Security\n");
  }

  std::vector<ScriptAction> script;
  for (const auto* list : {&at, &at_t}) {
    for (const auto& a : *list) {
      std::istringstream is(a);
      ScriptAction s{};
      std::string rest;
      if (!(is >> s.at_s) || !std::getline(is, rest)) {
        std::fprintf(stderr, "ground-console: bad --at/--at-t '%s' (want 'SECONDS COMMAND')\n", a.c_str());
        return 2;
      }
      s.line = rest;
      s.mission_time = list == &at_t;
      script.push_back(s);
    }
  }
  if (!headless && (isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0)) {
    std::fprintf(stderr, "ground-console: no terminal, running headless\n");
    headless = true;
  }

  ground::Console console(opt);
  std::string err;
  if (!limits_path.empty() && !console.limits().load_file(limits_path, &err)) {
    std::fprintf(stderr, "ground-console: %s\n", err.c_str());
    return 2;
  }
  if (!record_path.empty() && !console.recorder().open(record_path, &err)) {
    std::fprintf(stderr, "ground-console: %s\n", err.c_str());
    return 2;
  }
  if (!key_file.empty() && !console.signer().open(key_file, key_id, seq_file, &err)) {
    std::fprintf(stderr, "ground-console: %s\n", err.c_str());
    return 2;
  }
  if (opt.insecure) {
    std::fprintf(stderr, "ground-console: WARNING: --insecure: telecommands go out unauthenticated\n");
  }
  if (!console.link().open(domain, &err)) {
    std::fprintf(stderr, "ground-console: %s\n", err.c_str());
    return 3;
  }
  if (console.link().read_only()) {
    std::fprintf(stderr, "ground-console: read-only participant (no permission to publish commands)\n");
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  const std::int64_t start = ground::now_ns();
  auto run_script = [&] {
    if (console.telemetry_count() == 0) return;
    const double since = static_cast<double>(ground::now_ns() - console.first_recv_ns()) / 1e9;
    // A telecommand written before the flight's command reader is matched would be lost
    // (volatile QoS): hold scripted lines until it is, for up to 5 s past their time.
    const bool matched = console.link().command_readers() > 0;
    const double t = console.latest() ? console.latest()->t : 0.0;
    for (auto& s : script) {
      const bool due = s.mission_time ? t >= s.at_s : since >= s.at_s;
      if (!s.done && due && (matched || (!s.mission_time && since >= s.at_s + 5.0))) {
        s.done = true;
        bool q = false;
        console.execute(s.line, &q);
        if (q) g_stop = 1;
      }
    }
  };
  auto expired = [&] { return duration > 0 && static_cast<double>(ground::now_ns() - start) / 1e9 >= duration; };

  if (headless) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);
    console.on_log = [](const ground::LogLine& l) { std::printf("%s\n", l.text.c_str()); };
    while (g_stop == 0 && !expired()) {
      console.link().wait(20);
      console.pump();
      run_script();
    }
  } else {
    ground::Dashboard dash(&console);
    dash.run([&] { return g_stop != 0 || expired(); }, run_script);
  }
  console.pump();

  double rate = 0.0;
  if (console.telemetry_count() > 1) {
    rate = static_cast<double>(console.telemetry_count() - 1) /
           (static_cast<double>(console.latest_recv_ns() - console.first_recv_ns()) / 1e9);
  }
  const auto j = summary(console, rate);
  bool summary_failed = false;
  if (!summary_path.empty()) {
    std::ofstream out(summary_path);
    out << j.dump(2) << "\n";
    out.close();
    summary_failed = !out;
    if (summary_failed) std::fprintf(stderr, "ground-console: cannot write the summary %s\n", summary_path.c_str());
  }
  char hz[32], p50[32], p99[32];
  std::fprintf(stderr, "ground-console: %llu telemetry samples (%s, %llu lost, %llu rejected), %llu events, "
               "%llu acks rejected, latency p50 %s p99 %s\n",
               static_cast<unsigned long long>(console.telemetry_count()), ground::engineering(rate, "Hz", hz, sizeof hz),
               static_cast<unsigned long long>(console.telemetry_gaps()),
               static_cast<unsigned long long>(console.telemetry_rejected_total()),
               static_cast<unsigned long long>(console.event_count()),
               static_cast<unsigned long long>(console.verification().rejected_total()),
               ground::engineering(j["latency_us"]["p50"].get<double>() * 1e-6, "s", p50, sizeof p50),
               ground::engineering(j["latency_us"]["p99"].get<double>() * 1e-6, "s", p99, sizeof p99));
  if (console.recorder().failed()) {
    std::fprintf(stderr, "ground-console: recording failed: %s; %zu rows written, %zu not written\n",
                 console.recorder().error().c_str(), console.recorder().rows(), console.recorder().rows_lost());
    return 4;
  }
  return summary_failed ? 4 : 0;
}
