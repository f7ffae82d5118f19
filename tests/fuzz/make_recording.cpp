// Writes a ground-console recording with the console's own Recorder (the real header and row
// format): telemetry of a short KEEP run, events and command acknowledgements. The seed of the
// recording-parser fuzzer (fuzz_recording.py); nothing binary is committed.
//   fuzz_make_recording OUT.csv [SAMPLES]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "console/recorder.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: fuzz_make_recording OUT.csv [SAMPLES]\n");
    return 2;
  }
  const long samples = argc > 2 ? std::strtol(argv[2], nullptr, 10) : 20;
  ground::Recorder rec;
  std::string error;
  std::remove(argv[1]);  // a seed, made afresh each run (the Recorder never overwrites a file)
  if (!rec.open(argv[1], &error)) {
    std::fprintf(stderr, "fuzz_make_recording: %s\n", error.c_str());
    return 1;
  }
  bool ok = true;
  for (long k = 0; k < samples; ++k) {
    ground::Telemetry t{};
    t.spacecraft_id = 1;
    t.seq = static_cast<unsigned long long>(k);
    t.step = k * 10;
    t.t = static_cast<double>(k);
    t.mode = k < 3 ? 1 : 2;  // STANDBY, then KEEP
    t.e1 = 1e-3 / static_cast<double>(k + 1);
    t.e2 = -2e-4;
    t.e3_deg = 0.01;
    t.e4 = 1e-12;
    t.force_eci[0] = 1e-4;
    t.torque_body[2] = -3e-7;
    t.thrust_n[static_cast<std::size_t>(k) % 12] = 0.004;
    t.rho0 = 2000.0;
    t.alpha = t.beta = 0.002;
    ok = ok && rec.telemetry(t, 1000000 + k * 100000000);
    if (k == 3) {
      ground::Event e{};
      e.seq = 1;
      e.t = t.t;
      e.severity = 1;
      std::snprintf(e.text, sizeof e.text, "mode STANDBY -> KEEP, \"commanded\"");
      ok = ok && rec.event(e, 1000000 + k * 100000000);
      ground::CommandAck a{};
      a.cmd_id = 7;
      a.kind = 2;
      a.stage = 2;
      ok = ok && rec.ack(a, 1000000 + k * 100000000);
    }
  }
  if (!ok) {
    std::fprintf(stderr, "fuzz_make_recording: %s\n", rec.error().c_str());
    return 1;
  }
  return 0;
}
