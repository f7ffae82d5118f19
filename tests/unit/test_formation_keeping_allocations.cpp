// Zero heap allocations while evaluating the formation-keeping law: global operator new and
// every malloc call from the program's own objects are counted, and Eigen's own malloc path is
// forbidden (EIGEN_RUNTIME_NO_MALLOC, live here because this test and its copy of the GNC
// library are built with assertions on) during the calls.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"
#include "support/random_states.hpp"

namespace {

namespace fk = fsw::gnc::fk;

struct Counts {
  std::size_t news;
  std::size_t mallocs;
};

Counts allocations_over(int cycles, fk::OrbitConstraintKind kind) {
  fsw::test::FormationStateGenerator gen(1234);
  std::vector<fsw::test::RandomFormationState> states;
  states.reserve(static_cast<std::size_t>(cycles));
  for (int i = 0; i < cycles; ++i) {
    states.push_back(gen.next());
  }
  fk::FormationKeepingConfig cfg = fsw::test::section_v_config();
  cfg.orbit = kind;
  cfg.omega0 = 1.0381e-3;
  fk::ControlOutput out;
  int ok = 0;
  const fsw::test::AllocationScope scope;
  const std::size_t mallocs0 = fsw::test::malloc_call_count();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < cycles; ++i) {
    const auto& s = states[static_cast<std::size_t>(i)];
    ok += fk::evaluate_formation_keeping(cfg, 0.1 * i, s.leader, s.follower, s.target, &out) ==
          fsw::gnc::Status::kOk;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const Counts n{scope.allocations(), fsw::test::malloc_call_count() - mallocs0};
  EXPECT_EQ(ok, cycles);
  return n;
}

TEST(FormationKeepingAllocations, NoneOverNAnd2NCycles) {
  for (auto kind : {fk::OrbitConstraintKind::kProjectedCircularOrbit, fk::OrbitConstraintKind::kThreeAxis}) {
    for (int n : {500, 1000}) {
      const Counts c = allocations_over(n, kind);
      EXPECT_EQ(c.news, 0u) << n << " cycles";
      EXPECT_EQ(c.mallocs, 0u) << n << " cycles";
    }
  }
}

TEST(FormationKeepingAllocations, CounterSeesAllocations) {
  // The counter itself must be able to fail: a vector growth is two operator-new calls here.
  const fsw::test::AllocationScope scope;
  const std::size_t m0 = fsw::test::malloc_call_count();
  std::vector<int> v;
  v.push_back(1);
  v.reserve(100);
  EXPECT_GE(scope.allocations(), 2u);
  EXPECT_GE(fsw::test::malloc_call_count() - m0, 2u);  // operator new is malloc-based
}

TEST(FormationKeepingAllocationsDeathTest, EigenGuardIsLive) {
  // A dynamic-size Eigen object under set_is_malloc_allowed(false) must abort here; if the
  // guard were compiled out this test would fail, and the zero above would prove less.
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::MatrixXd m = Eigen::MatrixXd::Random(8, 8);
        Eigen::internal::set_is_malloc_allowed(true);
        std::printf("%f\n", m.sum());
      },
      "heap allocation is forbidden");
}

}  // namespace
