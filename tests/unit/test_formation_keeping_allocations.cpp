// Zero heap allocations while evaluating the formation-keeping law: global operator new is
// counted, and Eigen's own malloc path is forbidden (EIGEN_RUNTIME_NO_MALLOC) during the calls.
#include <gtest/gtest.h>

#include "gnc/formation_keeping/formation_keeping.hpp"
#include "support/allocation_counter.hpp"
#include "support/random_states.hpp"

namespace {

namespace fk = fsw::gnc::fk;

std::size_t allocations_over(int cycles, fk::OrbitConstraintKind kind) {
  fsw::test::FormationStateGenerator gen(1234);
  std::vector<fsw::test::RandomFormationState> states;
  states.reserve(static_cast<std::size_t>(cycles));
  for (int i = 0; i < cycles; ++i) {
    states.push_back(gen.next());
  }
  fk::FormationKeepingConfig cfg;
  cfg.orbit = kind;
  cfg.omega0 = 1.0381e-3;
  for (auto& g : cfg.gains) {
    g = {0.002, 0.002};
  }
  fk::ControlOutput out;
  int ok = 0;
  const fsw::test::AllocationScope scope;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < cycles; ++i) {
    const auto& s = states[static_cast<std::size_t>(i)];
    ok += fk::evaluate_formation_keeping(cfg, 0.1 * i, s.leader, s.follower, s.target, &out) ==
          fsw::gnc::Status::kOk;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  const std::size_t n = scope.allocations();
  EXPECT_EQ(ok, cycles);
  return n;
}

TEST(FormationKeepingAllocations, NoneOverNAnd2NCycles) {
  for (auto kind : {fk::OrbitConstraintKind::kProjectedCircularOrbit, fk::OrbitConstraintKind::kThreeAxis}) {
    EXPECT_EQ(allocations_over(500, kind), 0u);
    EXPECT_EQ(allocations_over(1000, kind), 0u);
  }
}

TEST(FormationKeepingAllocations, CounterSeesAllocations) {
  // The counter itself must be able to fail: a vector growth is two operator-new calls here.
  const fsw::test::AllocationScope scope;
  std::vector<int> v;
  v.push_back(1);
  v.reserve(100);
  EXPECT_GE(scope.allocations(), 2u);
}

}  // namespace
