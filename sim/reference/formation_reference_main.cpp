// formation-reference: the formation-keeping paper's Section V reference run.
//   formation-reference [--scenario cho2013|cho2013-uncontrolled|cho2013-pd|cho2013-3c]
//                       [--csv FILE] [--log-dt SECONDS] [--scenario-file FILE]
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "reference/formation_reference.hpp"

namespace {

using fsw::sim::ReferenceSample;

void write_header(std::ostream& os) {
  os << "t,X,Y,Z,Xd,Yd,Zd,u0,u1,u2,u3,ud0,ud1,ud2,ud3,XL,YL,ZL,XLd,YLd,ZLd,Fx,Fy,Fz,Gx,Gy,Gz,"
        "e1,e2,e3_deg,e4,sep_x,sep_y,sep_z,sep_rank,pd_ex,pd_ey,pd_ez,status\n";
}

template <typename V>
void put(std::ostream& os, const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    os << ',' << v(i);
  }
}

void write_row(std::ostream& os, const ReferenceSample& s) {
  os << s.t;
  put(os, s.follower.X);
  put(os, s.follower.Xd);
  put(os, s.follower.u);
  put(os, s.follower.ud);
  put(os, s.leader.r);
  put(os, s.leader.v);
  put(os, s.applied_force);
  put(os, s.control.torque_body);
  const auto& e = s.control.errors;
  os << ',' << e.e1 << ',' << e.e2 << ',' << e.e3_deg << ',' << e.e4;
  put(os, s.control.separation);
  os << ',' << s.control.separation_rank;
  put(os, s.pd_error);
  os << ',' << fsw::gnc::to_string(s.control.status) << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Reference run of the formation-keeping paper's numerical example (Section V)"};
  std::string scenario_name = "cho2013";
  std::string csv_path;
  std::string scenario_file = fsw::sim::default_cho2013_scenario_path();
  double log_dt = 10.0;
  app.add_option("--scenario", scenario_name, "cho2013 | cho2013-uncontrolled | cho2013-pd | cho2013-3c")
      ->check(CLI::IsMember({"cho2013", "cho2013-uncontrolled", "cho2013-pd", "cho2013-3c"}));
  app.add_option("--csv", csv_path, "write one row per log time to this CSV file");
  app.add_option("--log-dt", log_dt, "log interval, s")->check(CLI::PositiveNumber);
  app.add_option("--scenario-file", scenario_file, "scenario TOML")->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);

  fsw::sim::ReferenceOptions opt;
  fsw::sim::parse_reference_mode(scenario_name, &opt.mode);
  opt.log_dt = log_dt;
  std::unique_ptr<std::ofstream> csv;
  if (!csv_path.empty()) {
    csv = std::make_unique<std::ofstream>(csv_path);
    if (!*csv) {
      std::cerr << "formation-reference: cannot write " << csv_path << "\n";
      return 2;
    }
    csv->precision(17);
    write_header(*csv);
    opt.on_sample = [&csv](const ReferenceSample& s) { write_row(*csv, s); };
  }

  try {
    const fsw::sim::Cho2013Scenario sc = fsw::sim::load_cho2013_scenario(scenario_file);
    const fsw::sim::ReferenceSummary r = fsw::sim::run_reference(sc, opt);
    if (csv) {
      csv->flush();
      if (!*csv) {
        std::cerr << "formation-reference: write to " << csv_path << " failed\n";
        return 2;
      }
    }
    std::printf("scenario            %s\n", scenario_name.c_str());
    std::printf("n_L, P_L            %.8e rad/s, %.4f s; duration %.4f s\n", sc.mean_motion(),
                r.period, r.duration);
    std::printf("integration         %ld steps, %ld law evaluations, worst status: %s\n", r.steps,
                r.evaluations, fsw::gnc::to_string(r.worst_status));
    std::printf("initial errors      e1 %.6e m  e2 %.6e m  e3 %.6f deg  e4 %.3e\n", r.initial.e1,
                r.initial.e2, r.initial.e3_deg, r.initial.e4);
    std::printf("final errors        e1 %.3e m  e2 %.3e m  e3 %.3e deg  e4 %.3e\n",
                r.final_errors.e1, r.final_errors.e2, r.final_errors.e3_deg, r.final_errors.e4);
    std::printf("max over [1.95,2]PL |e1| %.3e m  |e2| %.3e m  e3 %.3e deg  |e4| %.3e\n",
                r.window_max.e1, r.window_max.e2, r.window_max.e3_deg, r.window_max.e4);
    if (opt.mode != fsw::sim::ReferenceMode::kUncontrolled) {
      std::printf("rank(P1 A21^T)      min %d max %d\n", r.rank_min, r.rank_max);
      std::printf("Baumgarte check     max |phi - phi_analytic| / max |phi_analytic|:");
      for (int j = 0; j < r.num_constraints; ++j) {
        std::printf(" %.2e", r.phi_rel_deviation[static_cast<std::size_t>(j)]);
      }
      std::printf("\n");
    }
    if (!std::isnan(r.first_separation_time)) {
      std::printf("separation holds first at t = %.6f s = %.7f P_L\n", r.first_separation_time,
                  r.first_separation_time / r.period);
    }
    if (opt.mode == fsw::sim::ReferenceMode::kPd) {
      std::printf("PD tracking error   mean over [1,2]P_L (%.3e, %.3e, %.3e) m; f_D/K_P = %.3e m\n",
                  r.pd_error_mean.x(), r.pd_error_mean.y(), r.pd_error_mean.z(),
                  sc.disturbance_fd / sc.kp);
      std::printf("                    max |e| over [1,2]P_L (%.3e, %.3e, %.3e) m\n",
                  r.pd_error_max.x(), r.pd_error_max.y(), r.pd_error_max.z());
    }
    return r.worst_status == fsw::gnc::Status::kOk ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "formation-reference: " << e.what() << "\n";
    return 2;
  }
}
