// Google Benchmark of the reconfiguration flight code: plan computation (constants from the
// boundary conditions, Eq. 77 root, attitude bound) and the per-step evaluation.
#include <benchmark/benchmark.h>

#include "gnc/reconfiguration/attitude_bound.hpp"
#include "gnc/reconfiguration/controller_step.hpp"
#include "gnc/reconfiguration/elliptic_bc.hpp"
#include "reconfiguration/paper_numbers.hpp"

namespace rc = fsw::gnc::reconfiguration;
namespace rs = reconfig_sim;

namespace {
rc::ReconfigurationProblem problem() {
  rc::ReconfigurationProblem pr;
  pr.omega = rs::kOmega;
  pr.x_initial = rc::to_scaled(rs::initial_physical_state(), rs::kOmega);
  pr.a_final = rs::kAf;
  pr.psi_offset = 0.0;
  return pr;
}

void BM_PlanFromBoundaryConditions(benchmark::State& st) {  // coast + Eqs. 61-73 + Gramian
  const auto pr = problem();
  rc::MinEnergyPlan plan;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rc::plan_for_times(pr, 7036.0, 18396.0, plan));
    benchmark::DoNotOptimize(plan.T0);
  }
}
BENCHMARK(BM_PlanFromBoundaryConditions);

void BM_Eq77Residual(benchmark::State& st) {  // one evaluation inside the root search
  const auto pr = problem();
  double r = 0.0;
  double t0 = 0.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rc::eq77_residual(pr, 18396.0, r, t0));
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Eq77Residual);

void BM_SolveEndTimeOnePeriod(benchmark::State& st) {  // tf roots in one orbital period
  const auto pr = problem();
  rc::EndTimeSolution sol;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rc::solve_end_time(pr, 12000.0, 12000.0 + 9952.8, sol));
    benchmark::DoNotOptimize(sol.count);
  }
}
BENCHMARK(BM_SolveEndTimeOnePeriod)->Unit(benchmark::kMillisecond);

void BM_AttitudeBound(benchmark::State& st) {  // Eq. 79 estimate + Newton exact bound
  const auto pr = problem();
  rc::MinEnergyPlan plan;
  (void)rc::plan_for_times(pr, 7036.0, 18396.0, plan);
  rc::AttitudeBound b;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rc::attitude_bound(plan, 0.0, b));
    benchmark::DoNotOptimize(b.exact);
  }
}
BENCHMARK(BM_AttitudeBound);

void BM_ControllerStep(benchmark::State& st) {  // input + tracker + allocation, per step
  const auto pr = problem();
  rc::MinEnergyPlan plan;
  (void)rc::plan_for_times(pr, 7036.0, 18396.0, plan);
  const rc::VehicleParams v{};
  const rc::StepConfig cfg{};
  rc::StepOutput out;
  rc::AttitudeState s{0.1, -rs::kOmega};
  double t = 7036.0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rc::controller_step(plan, v, cfg, t, s, out));
    benchmark::DoNotOptimize(out.allocation.f1);
    t += 0.1;
    if (t > 18396.0) {
      t = 7036.0;
    }
  }
}
BENCHMARK(BM_ControllerStep);
}  // namespace

BENCHMARK_MAIN();
