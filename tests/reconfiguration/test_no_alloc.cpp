// Zero heap allocation in the per-step evaluation (input, tracker, allocation) and in the
// plan computation. Global operator new/delete are replaced by counting, malloc-based
// versions (ASan-compatible, tests/support/allocation_counter.cpp); Eigen's run-time guard is armed with
// set_is_malloc_allowed(false) around the evaluation (its assertion is compiled out under
// EIGEN_NO_DEBUG, so in addition) every malloc call from this program's own object files,
// including Eigen code compiled into the flight library, is wrapped (-Wl,--wrap=malloc) and
// counted.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdlib>

#include "support/allocation_counter.hpp"
#include "support/malloc_counter.hpp"

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "paper_setup.hpp"

namespace rc = fsw::gnc::reconfiguration;
namespace rs = reconfig_sim;
using fsw::gnc::Status;

namespace {

struct Counts {
  long news;
  long mallocs;
  double checksum;
};

// N control steps of the flight code, with the attitude integrated in place (no allocation
// either way), starting from the inertially fixed start-up condition.
Counts run_steps(const rc::MinEnergyPlan& plan, long n) {
  const rc::VehicleParams v{};
  const rc::StepConfig cfg{};
  rc::StepOutput out;
  rc::AttitudeState s{0.0, -plan.omega};
  double checksum = 0.0;
  const double dt = 0.1;
  const long news0 = static_cast<long>(fsw::test::allocation_count());
  const long mallocs0 = static_cast<long>(fsw::test::malloc_call_count());
  Eigen::internal::set_is_malloc_allowed(false);
  for (long k = 0; k < n; ++k) {
    const double t = plan.t0 + dt * static_cast<double>(k);
    if (rc::controller_step(plan, v, cfg, t, s, out) != Status::kOk) {
      break;
    }
    s.psi_dot += dt * out.torque / v.jz;
    s.psi += dt * s.psi_dot;
    checksum += out.allocation.f1 + out.allocation.f2;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  return {static_cast<long>(fsw::test::allocation_count()) - news0, static_cast<long>(fsw::test::malloc_call_count()) - mallocs0, checksum};
}

}  // namespace

TEST(NoAlloc, CountersWork) {
  // The counters must see an allocation, otherwise a zero below proves nothing.
  const long n0 = static_cast<long>(fsw::test::allocation_count());
  const long m0 = static_cast<long>(fsw::test::malloc_call_count());
  int* volatile p = new int(3);
  void* q = std::malloc(16);
  static_cast<volatile char*>(q)[0] = 1;  // keep the pair from being optimised away
  EXPECT_EQ(static_cast<long>(fsw::test::allocation_count()) - n0, 1);
  EXPECT_GE(static_cast<long>(fsw::test::malloc_call_count()) - m0, 2);  // operator new is malloc-based
  std::free(q);
  delete p;
}

TEST(NoAlloc, PerStepEvaluationOverNAnd2NSteps) {
  const auto pr = reconfig_test::paper_problem(0.0);
  rc::MinEnergyPlan plan;
  ASSERT_EQ(rc::plan_for_times(pr, rs::kCases[0].t0, rs::kCases[0].tf, plan), Status::kOk);
  for (long n : {5000L, 10000L}) {
    const Counts c = run_steps(plan, n);
    EXPECT_EQ(c.news, 0) << n;
    EXPECT_EQ(c.mallocs, 0) << n;
    EXPECT_GT(c.checksum, 0.0);
  }
}

TEST(NoAlloc, PlanComputationAndBound) {
  const auto pr = reconfig_test::paper_problem(-30.0);
  const long news0 = static_cast<long>(fsw::test::allocation_count());
  const long mallocs0 = static_cast<long>(fsw::test::malloc_call_count());
  Eigen::internal::set_is_malloc_allowed(false);
  rc::MinEnergyPlan plan;
  rc::AttitudeBound b;
  rc::EndTimeSolution sol;
  const Status s1 = rc::plan_for_times(pr, rs::kCases[1].t0, rs::kCases[1].tf, plan);
  const Status s2 = rc::attitude_bound(plan, pr.psi_offset, b);
  const Status s3 = rc::solve_end_time(pr, 15000.0, 18000.0, sol);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(static_cast<long>(fsw::test::allocation_count()) - news0, 0);
  EXPECT_EQ(static_cast<long>(fsw::test::malloc_call_count()) - mallocs0, 0);
  EXPECT_EQ(s1, Status::kOk);
  EXPECT_EQ(s2, Status::kOk);
  EXPECT_EQ(s3, Status::kOk);
  EXPECT_GE(sol.count, 1u);
}
