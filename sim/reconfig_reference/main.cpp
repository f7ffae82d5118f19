// reconfig-reference: Section 4 of Yoshimura 2018 (two-thruster energy-optimal formation
// reconfiguration) with the flight library in the loop.
//   reconfig-reference --case 1 --csv out.csv --json out.json     reference run
//   reconfig-reference --solve --psi-offset-deg -30                Eqs. (76)-(77) roots
//   reconfig-reference --compare                                   open loop vs re-planning
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "config/scenario.hpp"
#include "reconfig_reference/scenarios.hpp"
#include "reconfig_reference/simulation.hpp"

namespace rs = reconfig_sim;
namespace rc = fsw::gnc::reconfiguration;

namespace {

rs::SimConfig case_config(const rs::ScenarioCase& pc, double dt) {
  rs::SimConfig c;
  c.omega = pc.omega;
  c.initial_state = pc.initial_physical_state();
  c.a_final = pc.a_final;
  c.psi_offset = rs::deg2rad(pc.psi_offset_deg);
  c.t0 = pc.t0;
  c.tf = pc.tf;
  c.dt = dt;
  c.vehicle = pc.vehicle;
  c.leader_radius = pc.leader_radius();
  c.mu = pc.mu;
  return c;
}

// `pc` gives the initial ellipse and the target size (the same in the three cases).
int run_solve(const rs::ScenarioCase& pc, double psi_offset_deg, double tf_lo, double tf_hi,
              const std::string& json_path) {
  rc::ReconfigurationProblem pr;
  pr.omega = pc.omega;
  pr.x_initial = rc::to_scaled(pc.initial_physical_state(), pc.omega);
  pr.a_final = pc.a_final;
  pr.psi_offset = rs::deg2rad(psi_offset_deg);
  rc::EndTimeSolution sol;
  const auto st = rc::solve_end_time(pr, tf_lo, tf_hi, sol);
  if (st != fsw::gnc::Status::kOk) {
    std::cerr << "solve failed: " << fsw::gnc::to_string(st) << "\n";
    return 1;
  }
  nlohmann::json j;
  j["psi_offset_deg"] = psi_offset_deg;
  j["roots"] = nlohmann::json::array();
  std::printf("Eq. (77) roots for psi_offset = %.3f deg, tf in [%.0f, %.0f] s:\n", psi_offset_deg,
              tf_lo, tf_hi);
  for (std::size_t i = 0; i < sol.count; ++i) {
    rc::MinEnergyPlan plan;
    rc::AttitudeBound b;
    (void)rc::plan_for_times(pr, sol.t0[i], sol.tf[i], plan);
    (void)rc::attitude_bound(plan, pr.psi_offset, b);
    std::printf("  t0 = %9.2f s  tf = %9.2f s  dt = %9.2f s  J = %.4e  bound est/exact = %.2f/%.2f deg\n",
                sol.t0[i], sol.tf[i], sol.tf[i] - sol.t0[i], plan.cost, rs::rad2deg(b.estimated),
                rs::rad2deg(b.exact));
    j["roots"].push_back({{"t0_s", sol.t0[i]}, {"tf_s", sol.tf[i]}, {"J", plan.cost},
                          {"bound_estimated_deg", rs::rad2deg(b.estimated)},
                          {"bound_exact_deg", rs::rad2deg(b.exact)}});
  }
  if (sol.relaxed) {
    std::printf("  no exact root; Eq. (78) relaxation: t0 = %.2f s tf = %.2f s Gamma = %.4f deg\n",
                sol.relaxed_t0, sol.relaxed_tf, rs::rad2deg(sol.gamma));
    j["relaxed"] = {{"t0_s", sol.relaxed_t0}, {"tf_s", sol.relaxed_tf},
                    {"gamma_deg", rs::rad2deg(sol.gamma)}};
  }
  if (!json_path.empty()) {
    std::ofstream(json_path) << j.dump(2) << "\n";
  }
  return 0;
}

int run_compare(const std::string& scenario_dir, double dt, int replan_every, double sigma_pos,
                double sigma_vel, std::uint64_t seed) {
  std::printf("| case | plant | guidance | nav noise | abs(a_f - 1000) (m) | final state error (m) | J (m^2/s^3) | max abs(Psi) (deg) | re-plans |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (int id = 1; id <= rs::kCaseCount; ++id) {
    const rs::ScenarioCase pc = rs::load_case(scenario_dir, id);
    struct Row { rs::Plant plant; int replan; bool noise; bool filter; const char* p; const char* g; };
    const Row rows[] = {
        {rs::Plant::kHcw, 0, false, true, "HCW", "open loop"},
        {rs::Plant::kNonlinear, 0, false, true, "nonlinear", "open loop"},
        {rs::Plant::kNonlinear, replan_every, false, true, "nonlinear", "re-planned (KF)"},
        {rs::Plant::kNonlinear, 0, true, true, "nonlinear", "open loop"},
        {rs::Plant::kNonlinear, replan_every, true, true, "nonlinear", "re-planned (KF)"},
        {rs::Plant::kNonlinear, replan_every, true, false, "nonlinear", "re-planned (raw meas.)"},
    };
    for (const auto& row : rows) {
      rs::SimConfig c = case_config(pc, dt);
      c.plant = row.plant;
      c.replan_every = row.replan;
      c.nav_filter = row.filter;
      if (row.noise) {
        c.sigma_pos = sigma_pos;
        c.sigma_vel = sigma_vel;
        c.seed = seed;
      }
      const rs::SimResult r = rs::simulate(c);
      if (r.status != fsw::gnc::Status::kOk) {
        std::cerr << "simulation failed: " << fsw::gnc::to_string(r.status) << "\n";
        return 1;
      }
      std::printf("| %d | %s | %s | %s | %.4f | %.4f | %.4e | %.2f | %d |\n", pc.id, row.p, row.g,
                  row.noise ? "yes" : "no", std::fabs(r.final_a - pc.a_final), r.final_state_error,
                  r.J_applied, rs::rad2deg(r.max_abs_Psi), r.replans);
    }
  }
  return 0;
}

// The reference run's summary: the plan, its cost (also over [t0, tf + P], as Table 1 counts
// it), the attitude bounds (Eq. 79 estimate, exact, simulated) and the end state.
nlohmann::json case_summary(const rs::ScenarioCase& pc, const rs::SimConfig& c, const rs::SimResult& r,
                            const std::string& plant) {
  const double period = 2.0 * std::numbers::pi / pc.omega;
  const double j_table_equiv = rc::input_energy(r.plan, c.t0, c.tf + period);
  nlohmann::json j;
  j["case"] = pc.id;
  j["dt_s"] = c.dt;
  j["t0_s"] = c.t0;
  j["tf_s"] = c.tf;
  j["J"] = r.J_plan;
  j["J_applied"] = r.J_applied;
  j["J_t0_to_tf_plus_one_period"] = j_table_equiv;
  j["bound_estimated_deg"] = rs::rad2deg(r.bound.estimated);
  j["bound_exact_deg"] = rs::rad2deg(r.bound.exact);
  j["bound_simulated_deg"] = rs::rad2deg(r.max_abs_Psi);
  j["Psi_t0_deg"] = rs::rad2deg(r.Psi0);
  j["final_a_m"] = r.final_a;
  j["final_state_error_m"] = r.final_state_error;
  j["min_thrust_N"] = r.min_thrust;
  j["negative_thrust_steps"] = r.negative_steps;
  j["torque_limited_steps"] = r.limited_steps;
  j["torque_limited_until_s"] = r.last_limited_t;
  j["replans"] = r.replans;
  j["T0"] = r.plan.T0;
  j["T1"] = r.plan.T1;
  j["Lambda"] = r.plan.Lambda;
  j["Theta_rad"] = r.plan.Theta;
  j["plant"] = plant;
  return j;
}

// The reference run of one case: summary JSON on stdout (and in json_path), CSV time history.
struct CaseRun {
  double dt = 0.1;
  std::string plant = "hcw";
  int replan_every = 0;
  double sigma_pos = 0.0, sigma_vel = 0.0;
  std::uint64_t seed = 1;
  bool ideal = false, no_startup = false;
  std::string initial_rate = "fixed";
  std::string csv_path, json_path;
  int csv_every = 10;
};

int run_case(const rs::ScenarioCase& pc, const CaseRun& o) {
  rs::SimConfig c = case_config(pc, o.dt);
  c.plant = o.plant == "nonlinear" ? rs::Plant::kNonlinear : rs::Plant::kHcw;
  c.replan_every = o.replan_every;
  c.sigma_pos = o.sigma_pos;
  c.sigma_vel = o.sigma_vel;
  c.seed = o.seed;
  c.ideal_actuation = o.ideal;
  c.step.limit_torque = !o.no_startup;
  c.initial_rate = o.initial_rate == "matched" ? rs::InitialRate::kMatched : rs::InitialRate::kInertiallyFixed;

  std::ofstream csv;
  long row_index = 0;
  if (!o.csv_path.empty()) {
    csv.open(o.csv_path);
    csv << "t,x,y,xd,yd,psi,Psi,ux,uy,f1,f2\n";
    csv.precision(12);
  }
  const rs::SimResult r = rs::simulate(c, [&](const rs::SimRow& w) {
    if (csv.is_open() && (row_index++ % o.csv_every == 0 || w.t >= c.tf)) {
      csv << w.t << ',' << w.x << ',' << w.y << ',' << w.xd << ',' << w.yd << ',' << w.psi << ','
          << w.Psi << ',' << w.ux << ',' << w.uy << ',' << w.f1 << ',' << w.f2 << '\n';
    }
  });
  if (r.status != fsw::gnc::Status::kOk) {
    std::cerr << "simulation failed: " << fsw::gnc::to_string(r.status) << "\n";
    return 1;
  }
  const nlohmann::json j = case_summary(pc, c, r, o.plant);
  std::cout << j.dump(2) << "\n";
  if (!o.json_path.empty()) {
    std::ofstream(o.json_path) << j.dump(2) << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Two-thruster energy-optimal formation reconfiguration, reference run"};
  int case_id = 1;
  CaseRun o;
  bool solve = false;
  bool compare = false;
  std::string scenario_dir = rs::default_scenario_dir();
  double psi_offset_deg = 0.0;
  double tf_lo = 8000.0;
  double tf_hi = 40000.0;
  app.add_option("--case", case_id, "Section 4 case (1, 2 or 3)")->check(CLI::Range(1, 3));
  app.add_option("--csv", o.csv_path, "time history: t,x,y,xd,yd,psi,Psi,ux,uy,f1,f2");
  app.add_option("--csv-every", o.csv_every, "write every N-th step to the CSV")->check(CLI::PositiveNumber);
  app.add_option("--json", o.json_path, "summary JSON");
  app.add_option("--dt", o.dt, "control/integration step, s")->check(CLI::PositiveNumber);
  app.add_option("--plant", o.plant, "hcw or nonlinear")->check(CLI::IsMember({"hcw", "nonlinear"}));
  app.add_option("--replan", o.replan_every, "re-plan every N steps (0 = open loop)");
  app.add_option("--sigma-pos", o.sigma_pos, "position noise 1-sigma, m");
  app.add_option("--sigma-vel", o.sigma_vel, "velocity noise 1-sigma, m/s");
  app.add_option("--seed", o.seed, "noise seed");
  app.add_flag("--ideal", o.ideal, "apply the reference acceleration directly (no attitude loop)");
  app.add_flag("--no-startup-handling", o.no_startup, "disable the start-up torque clamp");
  app.add_option("--initial-rate", o.initial_rate, "fixed (omega_z = 0) or matched")
      ->check(CLI::IsMember({"fixed", "matched"}));
  app.add_flag("--solve", solve, "solve Eqs. (76)-(77) for --psi-offset-deg");
  app.add_option("--psi-offset-deg", psi_offset_deg, "attitude offset for --solve, deg");
  app.add_option("--tf-min", tf_lo, "search window start for --solve, s");
  app.add_option("--tf-max", tf_hi, "search window end for --solve, s");
  app.add_flag("--compare", compare, "open loop vs re-planned on the nonlinear plant (markdown)");
  app.add_option("--scenario-dir", scenario_dir,
                 "directory of the case files yoshimura2018_case{1,2,3}_sil.toml (default: the source tree's sim/scenarios)")
      ->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);

  try {
    if (solve) {
      return run_solve(rs::load_case(scenario_dir, 1), psi_offset_deg, tf_lo, tf_hi, o.json_path);
    }
    if (compare) {
      return run_compare(scenario_dir, o.dt, o.replan_every > 0 ? o.replan_every : 600,
                         o.sigma_pos > 0.0 ? o.sigma_pos : 0.03, o.sigma_vel > 0.0 ? o.sigma_vel : 0.0025, o.seed);
    }
    return run_case(rs::load_case(scenario_dir, case_id), o);
  } catch (const fsw::config::ConfigError& e) {
    std::fprintf(stderr, "reconfig-reference: %s\n", e.what());
    return 2;
  }
}
