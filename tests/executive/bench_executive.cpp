// Benchmarks (not tests): the flight side of one control cycle, in process.
//   BM_GncCycle: packet validation, mid-step prediction, law, allocation, CAN encoding.
//   BM_ExecutiveTick: the whole executive tick over in-process LCM (memq) and the loopback bus,
//                     i.e. sensor packet in -> last command frame out, without the network.
// The end-to-end numbers (two processes, real LCM) are in sim's timing.json (docs/sil.md).
#include <benchmark/benchmark.h>

#include "executive/executive.hpp"
#include "io/loopback_can.hpp"
#include "sil_fixture.hpp"

namespace {

void BM_GncCycle(benchmark::State& st) {
  const auto sc = fsw::test::paper_scenario();
  const auto state = fsw::test::initial_plant_state(sc);
  fsw::executive::GncCycle gnc;
  gnc.init(fsw::test::gnc_config(sc));
  fsw::executive::CycleOutput out;
  std::int64_t k = 0;
  for (auto _ : st) {
    auto m = fsw::test::sensor_from(state, k, 0.1);
    (void)gnc.offer_sensor(m, k * gnc.config().base_period_ns);
    gnc.step(static_cast<std::uint64_t>(k), &out);
    benchmark::DoNotOptimize(out.frames);
    ++k;
  }
}
BENCHMARK(BM_GncCycle);

void BM_ExecutiveTick(benchmark::State& st) {
  fsw::io::LcmBus bus;
  if (!bus.open("memq://")) {
    st.SkipWithError("memq");
    return;
  }
  fsw::io::LoopbackCanBus can;
  const auto sc = fsw::test::paper_scenario();
  const auto state = fsw::test::initial_plant_state(sc);
  fsw::executive::ExecutiveConfig cfg;
  cfg.gnc = fsw::test::gnc_config(sc);
  fsw::executive::Executive exec(&bus, &bus, &can.endpoint(0), cfg);
  if (!exec.init()) {
    st.SkipWithError("init");
    return;
  }
  fsw::io::LcmOutbox<formation_sensor_t> out(&bus, "SIL_SENSOR", &formation_sensor_t_encode);
  std::int64_t k = 0;
  fsw::io::CanFrame f{};
  for (auto _ : st) {
    (void)out.publish(fsw::test::sensor_from(state, k++, 0.1));
    exec.tick_once(50000000);
    while (can.endpoint(1).receive(&f, 0) == fsw::io::RxStatus::kFrame) {
    }
  }
}
BENCHMARK(BM_ExecutiveTick);

}  // namespace

BENCHMARK_MAIN();
