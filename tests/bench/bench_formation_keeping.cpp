// One full formation-keeping evaluation (constraints + closed form, Eq. 63) against the
// generic Udwadia-Kalaba pseudo-inverse form (Eq. 11a, dynamic-size SVD) on identical states.
// Run: <build>/bin/bench-formation-keeping  (report the ratio of the two times of one run).
#include <benchmark/benchmark.h>

#include <vector>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "support/generic_pinv.hpp"
#include "support/random_states.hpp"
#include "unit/control_law_fixture.hpp"

namespace {

namespace fk = fsw::gnc::fk;

const std::vector<fsw::test::RandomFormationState>& states() {
  static const std::vector<fsw::test::RandomFormationState> s = [] {
    fsw::test::FormationStateGenerator gen(2013);
    std::vector<fsw::test::RandomFormationState> v;
    for (int i = 0; i < 256; ++i) {
      v.push_back(gen.next());
    }
    return v;
  }();
  return s;
}

fk::FormationKeepingConfig config() { return fsw::test::section_v_config(); }

void BM_ClosedFormEq63(benchmark::State& st) {
  const auto cfg = config();
  const auto& s = states();
  fk::ControlOutput out;
  std::size_t i = 0;
  for (auto _ : st) {
    const auto& x = s[i++ & 255u];
    benchmark::DoNotOptimize(
        fk::evaluate_formation_keeping(cfg, 0.0, x.leader, x.follower, x.target, &out));
    benchmark::DoNotOptimize(out.force_eci.data());
  }
}
BENCHMARK(BM_ClosedFormEq63);

void BM_GenericPseudoInverseEq11a(benchmark::State& st) {
  const auto& s = states();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto p = fsw::test::law_pieces(s[i++ & 255u]);
    const auto f = fk::assemble_full_system<2>(p.pco, p.att, p.plant);
    const Eigen::MatrixXd M = f.M_inv.inverse();
    const Eigen::VectorXd q = fsw::test::udwadia_kalaba_pinv(f.A, f.b, M, f.a);
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_GenericPseudoInverseEq11a);

void BM_GenericFixedSizeEq54(benchmark::State& st) {
  const auto& s = states();
  std::size_t i = 0;
  for (auto _ : st) {
    const auto p = fsw::test::law_pieces(s[i++ & 255u]);
    fsw::gnc::Vec<7> q;
    benchmark::DoNotOptimize(fk::generic_control<2>(p.pco, p.att, p.plant, &q));
    benchmark::DoNotOptimize(q.data());
  }
}
BENCHMARK(BM_GenericFixedSizeEq54);

}  // namespace

BENCHMARK_MAIN();
