// Zero heap allocation in the per-step evaluation (input, tracker, allocation) and in the
// plan computation. Global operator new/delete are replaced by counting, malloc-based
// versions (ASan-compatible); Eigen's own run-time malloc guard is switched off around the
// evaluation; and malloc/free called from this program's own object files (including every
// Eigen routine compiled into the flight library) are wrapped (-Wl,--wrap=malloc) and counted.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <atomic>
#include <cstdlib>
#include <new>

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "paper_setup.hpp"

namespace {
std::atomic<long> g_new_count{0};
std::atomic<long> g_malloc_count{0};
}  // namespace

void* operator new(std::size_t n) {
  g_new_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_new_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

extern "C" {
void* __real_malloc(std::size_t n);  // NOLINT(bugprone-reserved-identifier)
void* __wrap_malloc(std::size_t n) {  // NOLINT(bugprone-reserved-identifier)
  g_malloc_count.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}
}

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
  const long news0 = g_new_count.load();
  const long mallocs0 = g_malloc_count.load();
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
  return {g_new_count.load() - news0, g_malloc_count.load() - mallocs0, checksum};
}

}  // namespace

TEST(NoAlloc, CountersWork) {
  // The counters must see an allocation, otherwise a zero below proves nothing.
  const long n0 = g_new_count.load();
  const long m0 = g_malloc_count.load();
  int* volatile p = new int(3);
  void* q = std::malloc(16);
  static_cast<volatile char*>(q)[0] = 1;  // keep the pair from being optimised away
  EXPECT_EQ(g_new_count.load() - n0, 1);
  EXPECT_GE(g_malloc_count.load() - m0, 2);  // operator new is malloc-based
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
  const long news0 = g_new_count.load();
  const long mallocs0 = g_malloc_count.load();
  Eigen::internal::set_is_malloc_allowed(false);
  rc::MinEnergyPlan plan;
  rc::AttitudeBound b;
  rc::EndTimeSolution sol;
  const Status s1 = rc::plan_for_times(pr, rs::kCases[1].t0, rs::kCases[1].tf, plan);
  const Status s2 = rc::attitude_bound(plan, pr.psi_offset, b);
  const Status s3 = rc::solve_end_time(pr, 15000.0, 18000.0, sol);
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(g_new_count.load() - news0, 0);
  EXPECT_EQ(g_malloc_count.load() - mallocs0, 0);
  EXPECT_EQ(s1, Status::kOk);
  EXPECT_EQ(s2, Status::kOk);
  EXPECT_EQ(s3, Status::kOk);
  EXPECT_GE(sol.count, 1u);
}
