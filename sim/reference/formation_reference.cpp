#include "reference/formation_reference.hpp"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "gnc/attitude/quaternion.hpp"
#include "gnc/formation_keeping/pd_addon.hpp"
#include "gnc/orbit/earth_gravity.hpp"

namespace fsw::sim {
namespace {

namespace odeint = boost::numeric::odeint;
using gnc::Vec3;
using gnc::Vec4;

// [rho, rho', u, u'] of the follower (0..13), [r_L, v_L] (14..19), and the undisturbed reference
// follower q_ref of Eq. (89) (20..33, PD mode only). The follower's translation is integrated
// as rho = X - r_L: the same dynamics as Eq. (70), but the integrator's relative error control
// then acts on a 2 km vector instead of a 7000 km one (1e-13 of 7e6 m is 0.7 um per step,
// which would swamp the 1e-7 m constraint errors the paper reports).
constexpr std::size_t kStateSize = 34;
using State = std::array<double, kStateSize>;

struct Unpacked {
  gnc::fk::FollowerState f, ref;
  gnc::fk::LeaderState l;
};

Vec3 v3(const State& x, std::size_t i) { return Vec3(x[i], x[i + 1], x[i + 2]); }
Vec4 v4(const State& x, std::size_t i) { return Vec4(x[i], x[i + 1], x[i + 2], x[i + 3]); }
template <typename V>
void put(State& x, std::size_t i, const V& v) {
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    x[i + static_cast<std::size_t>(k)] = v(k);
  }
}

Unpacked unpack(const State& x) {
  Unpacked s;
  s.l = {v3(x, 14), v3(x, 17)};
  s.f = {s.l.r + v3(x, 0), s.l.v + v3(x, 3), v4(x, 6), v4(x, 10)};
  s.ref = {s.l.r + v3(x, 20), s.l.v + v3(x, 23), v4(x, 26), v4(x, 30)};
  return s;
}

// phi(t) of phi'' + alpha phi' + beta phi = 0 from phi(0), phi'(0) (underdamped: beta > alpha^2/4).
double baumgarte_solution(double phi0, double phid0, double alpha, double beta, double t) {
  const double wd = std::sqrt(beta - 0.25 * alpha * alpha);
  return std::exp(-0.5 * alpha * t) *
         (phi0 * std::cos(wd * t) + (phid0 + 0.5 * alpha * phi0) / wd * std::sin(wd * t));
}

class ReferenceSystem {
 public:
  ReferenceSystem(const Cho2013Scenario& s, ReferenceMode mode)
      : s_(s), mode_(mode), config_(controller_config(s, mode)), n_(s.mean_motion()) {}

  // Evaluates the law at the actual state, and the derivative of the whole state.
  void derivative(const State& x, State& dxdt, double t, ReferenceSample* sample) {
    const Unpacked u = unpack(x);
    const gnc::fk::TargetState target{u.l.r, u.l.v, gnc::gravity_j2(u.l.r, s_.earth)};
    gnc::fk::ControlOutput out;
    const gnc::Status st = gnc::fk::evaluate_formation_keeping(config_, t, u.l, u.f, target, &out);
    ++evaluations_;
    if (mode_ != ReferenceMode::kUncontrolled) {  // uncontrolled: the law is only a monitor
      note_status(st);
    }

    Vec3 accel_X = gnc::gravity_j2(u.f.X, s_.earth);
    Vec4 accel_u = gnc::quat_free_acceleration(u.f.u, u.f.ud, s_.inertia);
    Vec3 applied = Vec3::Zero();
    Vec3 pd_error = Vec3::Zero();
    if (mode_ != ReferenceMode::kUncontrolled && st == gnc::Status::kOk) {
      accel_X = out.accel_X;
      accel_u = out.accel_u;
      applied = out.force_eci;
    }
    dxdt.fill(0.0);
    if (mode_ == ReferenceMode::kPd) {
      // Eq. (90): disturbance on the three translational coordinates (the print lists six
      // entries for the 7-vector q; the last three are zero and the quaternion part gets none).
      const double fd = s_.disturbance_fd;
      const Vec3 disturbance(fd + 0.1 * fd * std::sin(n_ * t), fd + 0.1 * fd * std::cos(n_ * t), fd);
      // Eq. (89) add-on on the translational error e = X_ref - X (gains in kg/s, kg/s^2),
      // formed from the relative states: (r_L + rho_ref) - (r_L + rho) would carry 1e-9 m of
      // rounding, enough noise in K_P e to force the integrator into tiny steps.
      const Vec3 rho = v3(x, 0), rhod = v3(x, 3), rho_ref = v3(x, 20), rhod_ref = v3(x, 23);
      pd_error = rho_ref - rho;
      const Vec3 pd = gnc::fk::pd_addon_force({s_.kd, s_.kp}, rho_ref, rhod_ref, rho, rhod);
      applied += pd;
      accel_X += (disturbance + pd) / s_.mass;
      // The reference q_ref: Eq. (70) integrated without disturbance.
      gnc::fk::ControlOutput ref_out;
      const gnc::Status rs =
          gnc::fk::evaluate_formation_keeping(config_, t, u.l, u.ref, target, &ref_out);
      ++evaluations_;
      note_status(rs);
      put(dxdt, 20, u.ref.Xd - u.l.v);
      put(dxdt, 23, ref_out.accel_X - target.acc);
      put(dxdt, 26, u.ref.ud);
      put(dxdt, 30, ref_out.accel_u);
    }
    put(dxdt, 0, u.f.Xd - u.l.v);
    put(dxdt, 3, accel_X - target.acc);
    put(dxdt, 6, u.f.ud);
    put(dxdt, 10, accel_u);
    put(dxdt, 14, u.l.v);
    put(dxdt, 17, target.acc);
    if (sample != nullptr) {
      sample->t = t;
      sample->follower = u.f;
      sample->leader = u.l;
      sample->control = out;
      sample->applied_force = applied;
      sample->pd_error = pd_error;
    }
  }

  long evaluations() const { return evaluations_; }
  gnc::Status worst_status() const { return worst_; }
  const gnc::fk::FormationKeepingConfig& config() const { return config_; }

 private:
  void note_status(gnc::Status st) {
    if (st != gnc::Status::kOk && worst_ == gnc::Status::kOk) {
      worst_ = st;
    }
  }

  const Cho2013Scenario& s_;
  ReferenceMode mode_;
  gnc::fk::FormationKeepingConfig config_;
  double n_;
  long evaluations_ = 0;
  gnc::Status worst_ = gnc::Status::kOk;
};

State initial_state(const Cho2013Scenario& s) {
  const InitialConditions ic = initial_conditions(s);
  State x{};
  put(x, 0, Vec3(ic.X - ic.leader_r));
  put(x, 3, Vec3(ic.Xd - ic.leader_v));
  put(x, 6, ic.u);
  put(x, 10, ic.ud);
  put(x, 14, ic.leader_r);
  put(x, 17, ic.leader_v);
  put(x, 20, Vec3(ic.X - ic.leader_r));
  put(x, 23, Vec3(ic.Xd - ic.leader_v));
  put(x, 26, ic.u);
  put(x, 30, ic.ud);
  return x;
}

void max_abs(double v, double* m) { *m = std::max(*m, std::fabs(v)); }

// Accumulates everything the summary reports from a sample.
class SummaryBuilder {
 public:
  SummaryBuilder(const Cho2013Scenario& s, ReferenceMode mode, ReferenceSummary* out)
      : s_(s), mode_(mode), out_(out) {}

  void add(const ReferenceSample& smp, bool is_step_end) {
    const double P = out_->period;
    const gnc::fk::ControlOutput& c = smp.control;
    if (!have_first_) {
      have_first_ = true;
      out_->initial = c.errors;
      out_->num_constraints = c.num_constraints;
      phi0_ = c.phi;
      phid0_ = c.phi_dot;
    }
    if (smp.t >= 1.95 * P - 1e-9) {
      max_abs(c.errors.e1, &out_->window_max.e1);
      max_abs(c.errors.e2, &out_->window_max.e2);
      max_abs(c.errors.e3_deg, &out_->window_max.e3_deg);
      max_abs(c.errors.e4, &out_->window_max.e4);
    }
    for (int i = 0; i < 3; ++i) {
      max_abs(smp.applied_force(i), &out_->max_force(i));
    }
    if (mode_ != ReferenceMode::kUncontrolled && c.status == gnc::Status::kOk) {
      out_->rank_min = std::min(out_->rank_min, c.separation_rank);
      out_->rank_max = std::max(out_->rank_max, c.separation_rank);
      for (int j = 0; j < c.num_constraints; ++j) {
        const auto k = static_cast<std::size_t>(j);
        const double an = baumgarte_solution(phi0_[k], phid0_[k], s_.alpha, s_.beta, smp.t);
        phi_an_max_[k] = std::max(phi_an_max_[k], std::fabs(an));
        dev_max_[k] = std::max(dev_max_[k], std::fabs(c.phi[k] - an));
      }
    }
    if (mode_ == ReferenceMode::kPd && smp.t >= P && is_step_end) {
      // Trapezoidal mean over [P, 2P] from the step ends.
      if (have_last_pd_) {
        const double dt = smp.t - last_pd_t_;
        pd_integral_ += 0.5 * dt * (smp.pd_error + last_pd_);
        pd_time_ += dt;
      }
      last_pd_ = smp.pd_error;
      last_pd_t_ = smp.t;
      have_last_pd_ = true;
      for (int i = 0; i < 3; ++i) {
        max_abs(smp.pd_error(i), &out_->pd_error_max(i));
      }
    }
    out_->final_errors = c.errors;
  }

  void finish() {
    for (std::size_t k = 0; k < 6; ++k) {
      out_->phi_rel_deviation[k] = phi_an_max_[k] > 0.0 ? dev_max_[k] / phi_an_max_[k] : 0.0;
    }
    if (pd_time_ > 0.0) {
      out_->pd_error_mean = pd_integral_ / pd_time_;
    }
  }

 private:
  const Cho2013Scenario& s_;
  ReferenceMode mode_;
  ReferenceSummary* out_;
  bool have_first_ = false;
  std::array<double, 6> phi0_{}, phid0_{}, phi_an_max_{}, dev_max_{};
  bool have_last_pd_ = false;
  Vec3 last_pd_ = Vec3::Zero();
  double last_pd_t_ = 0.0;
  Vec3 pd_integral_ = Vec3::Zero();
  double pd_time_ = 0.0;
};

}  // namespace

bool parse_reference_mode(const std::string& name, ReferenceMode* mode) {
  if (name == "cho2013") {
    *mode = ReferenceMode::kControlled;
  } else if (name == "cho2013-uncontrolled") {
    *mode = ReferenceMode::kUncontrolled;
  } else if (name == "cho2013-pd") {
    *mode = ReferenceMode::kPd;
  } else if (name == "cho2013-3c") {
    *mode = ReferenceMode::kThreeAxis;
  } else {
    return false;
  }
  return true;
}

gnc::fk::FormationKeepingConfig controller_config(const Cho2013Scenario& s, ReferenceMode mode) {
  gnc::fk::FormationKeepingConfig c;
  c.gravity = s.earth;
  c.mass = s.mass;
  c.inertia = s.inertia;
  c.j0 = s.j0;
  c.rho0 = s.rho0;
  c.orbit = mode == ReferenceMode::kThreeAxis ? gnc::fk::OrbitConstraintKind::kThreeAxis
                                              : gnc::fk::OrbitConstraintKind::kProjectedCircularOrbit;
  c.omega0 = s.mean_motion();  // the PCO's own rate: y = rho0 cos(n_L t), z = rho0 sin(n_L t)
  c.phase0 = 0.0;
  for (gnc::fk::BaumgarteGains& g : c.gains) {
    g = {s.alpha, s.beta};
  }
  return c;
}

ReferenceSummary run_reference(const Cho2013Scenario& scenario, const ReferenceOptions& options) {
  ReferenceSummary summary;
  summary.period = scenario.period();
  summary.duration = scenario.duration_periods * summary.period;
  ReferenceSystem sys(scenario, options.mode);
  SummaryBuilder builder(scenario, options.mode, &summary);
  auto rhs = [&sys](const State& x, State& dxdt, double t) { sys.derivative(x, dxdt, t, nullptr); };
  auto sample_at = [&sys](const State& x, double t) {
    ReferenceSample smp;
    State scratch{};
    sys.derivative(x, scratch, t, &smp);
    return smp;
  };

  auto stepper = odeint::make_dense_output(scenario.abs_tol, scenario.rel_tol,
                                           odeint::runge_kutta_dopri5<State>());
  const double t_end = summary.duration;
  State x = initial_state(scenario);
  stepper.initialize(x, 0.0, 0.1);

  ReferenceSample prev = sample_at(x, 0.0);
  builder.add(prev, true);
  if (options.on_sample) {
    options.on_sample(prev);
  }
  const bool track_separation = options.mode == ReferenceMode::kControlled ||
                                options.mode == ReferenceMode::kPd;
  double next_log = options.log_dt;
  State xs{};
  while (stepper.current_time() < t_end) {
    stepper.do_step(rhs);
    ++summary.steps;
    const double t0 = stepper.previous_time();
    const double t1 = std::min(stepper.current_time(), t_end);
    while (next_log <= t1 + 1e-9 * t_end && next_log <= t_end + 1e-9) {
      stepper.calc_state(std::min(next_log, t_end), xs);
      const ReferenceSample smp = sample_at(xs, std::min(next_log, t_end));
      builder.add(smp, false);
      if (options.on_sample) {
        options.on_sample(smp);
      }
      next_log += options.log_dt;
    }
    stepper.calc_state(t1, xs);
    const ReferenceSample cur = sample_at(xs, t1);
    builder.add(cur, true);
    // Separation principle (Eq. 74): P1 A21^T alpha0A = n (n . A21^T alpha0A) with n spanning
    // null(A11), so its three components vanish together; bracket the first sign change of
    // the component along the previous sample's direction and bisect on the dense output.
    if (track_separation && std::isnan(summary.first_separation_time) &&
        prev.control.separation.dot(cur.control.separation) < 0.0) {
      const Vec3 dir = prev.control.separation;
      double a = t0, b = t1;
      for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (a + b);
        stepper.calc_state(m, xs);
        if (sample_at(xs, m).control.separation.dot(dir) > 0.0) {
          a = m;
        } else {
          b = m;
        }
      }
      summary.first_separation_time = 0.5 * (a + b);
    }
    prev = cur;
  }
  builder.finish();
  summary.evaluations = sys.evaluations();
  summary.worst_status = sys.worst_status();
  return summary;
}

}  // namespace fsw::sim
