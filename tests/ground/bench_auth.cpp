// Cost of authenticating one telecommand (Google Benchmark; a program, not a test):
//   Verify          decode + HMAC-SHA-256 over the 77-byte canonical encoding + constant-time
//                   compare + key and sequence checks (CommandAuthenticator::check), valid MAC
//   VerifyBadMac    the same with a forged MAC (what a flood costs per command)
//   OpenSslHmac     OpenSSL's one-shot HMAC() on the same bytes (allocates a context per call):
//                   the reference the precomputed keyed states are measured against
//   AcceptPersist   check + advancing the sequence + the atomic state write with fsync (the
//                   bridge thread's cost per accepted command, /tmp's file system)
// Each reports its time as a fraction of the 100 ms control cycle (cho2013_sil.toml, 10 Hz).
#include <benchmark/benchmark.h>
#include <openssl/hmac.h>

#include <cstdio>

#include "io/dds/telecommand.hpp"
#include "security/command_auth.hpp"

namespace fs = fsw::security;
namespace fd = fsw::io::dds;

namespace {

constexpr double kCycleS = 0.1;

struct Setup {
  fs::CommandAuthenticator auth;
  fs::KeyEntry key{};
  fs::HmacSha256 ground;
  formation_ground_Telecommand wire{};
  Setup() {
    key.key_id = 9;
    key.key.fill(0x3c);
    auth.add_key(key);
    std::remove("/tmp/fsw-bench-auth-state");
    char err[fs::kErrorMax];
    auth.open_state("/tmp/fsw-bench-auth-state", true, err, sizeof err);
    ground.set_key(key.key.data(), key.key.size());
    wire.spacecraft_id = 1;
    wire.cmd_id = 5;
    wire.kind = 2;
    wire.args[0] = 1500.0;
    wire.key_id = 9;
    wire.seq = 1;
    sign(1);
  }
  void sign(std::uint64_t seq) {
    wire.seq = seq;
    fd::Telecommand c{};
    fd::decode_telecommand(wire, &c);
    fs::Mac m{};
    fs::sign(ground, c, &m);
    for (std::size_t i = 0; i < 32; ++i) wire.mac[i] = m[i];
  }
};

void report(benchmark::State& state) {
  // CPU seconds per iteration / cycle seconds (kIsRate divides by the CPU time, kInvert flips).
  state.counters["fraction_of_cycle"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kCycleS,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Verify(benchmark::State& state) {
  static Setup s;
  for (auto _ : state) {
    fd::Telecommand c{};
    fd::decode_telecommand(s.wire, &c);
    benchmark::DoNotOptimize(s.auth.check(c, s.wire.mac));
  }
  report(state);
}

void BM_VerifyBadMac(benchmark::State& state) {
  static Setup s;
  formation_ground_Telecommand w = s.wire;
  w.mac[3] ^= 1;
  for (auto _ : state) {
    fd::Telecommand c{};
    fd::decode_telecommand(w, &c);
    benchmark::DoNotOptimize(s.auth.check(c, w.mac));
  }
  report(state);
}

void BM_OpenSslHmac(benchmark::State& state) {
  static Setup s;
  fd::Telecommand c{};
  fd::decode_telecommand(s.wire, &c);
  fs::Canonical enc{};
  fs::canonical_encoding(c, &enc);
  unsigned char out[32];
  unsigned len = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(HMAC(EVP_sha256(), s.key.key.data(), 32, enc.data(), enc.size(), out, &len));
  }
  report(state);
}

void BM_AcceptPersist(benchmark::State& state) {
  static Setup s;
  static std::uint64_t seq = 1;  // across repetitions: every accept advances and persists
  for (auto _ : state) {
    state.PauseTiming();
    s.sign(++seq);
    state.ResumeTiming();
    fd::Telecommand c{};
    fd::decode_telecommand(s.wire, &c);
    benchmark::DoNotOptimize(s.auth.accept(c, s.wire.mac));
  }
  report(state);
}

}  // namespace

BENCHMARK(BM_Verify);
BENCHMARK(BM_VerifyBadMac);
BENCHMARK(BM_OpenSslHmac);
BENCHMARK(BM_AcceptPersist)->Iterations(200);
BENCHMARK_MAIN();
