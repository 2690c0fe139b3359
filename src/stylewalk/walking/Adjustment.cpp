#include "stylewalk/walking/Adjustment.hpp"

#include <chrono>
#include <cmath>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::walking {

Adjustment::Adjustment(const AdjustmentParams& p, double control_dt, const control::Plan& nominal)
    : p_(p),
      ticks_per_solve_(static_cast<int>(std::lround(p.mpc.sampling_time / control_dt))),
      dt_(control_dt),
      mpc_(p.mpc),
      disturbance_(p.disturbance),
      timing_(p.mpc.sampling_time * 1e3) {
  if (ticks_per_solve_ < 1 || std::abs(ticks_per_solve_ * control_dt - p.mpc.sampling_time) > 1e-9) {
    throw io::InputError("adjustment.sampling_time must be a multiple of plant.control_dt");
  }
  if (p.threaded) {
    async_ = std::make_unique<AsyncAdjustment>(mpc_, nominal);
    warmUp(nominal);
  }
}

void Adjustment::warmUp(const control::Plan& nominal) {
  const double t0 = nominal.centroidal.t0;
  const control::CentroidalSample s = nominal.centroidal.at(t0);
  adjustment::MpcState state;
  state.com = s.com, state.com_vel = s.com_vel, state.ang_mom = s.ang_mom;
  async_->request(t0, state, p_.mpc.max_iterations, nominal, nominal.feet);
  async_->wait();
  async_->ready();  // neither applied nor timed: the run's first solve starts warm from it
}

void Adjustment::filterInnovation(double t, const AdjustmentFeedback& fb, const control::Plan& control) {
  const control::CentroidalSample s = control.centroidal.at(t);
  const Eigen::Vector3d raw[3] = {fb.com - s.com, fb.com_vel - s.com_vel, fb.ang_mom - s.ang_mom};
  for (int q = 0; q < 3; ++q) {
    const double tau = p_.feedback_filter_time[q];
    if (tick_ == 0 || tau <= 0)
      innovation_[q] = raw[q];
    else
      innovation_[q] += dt_ / (dt_ + tau) * (raw[q] - innovation_[q]);
  }
}

adjustment::MpcState Adjustment::initialState(double t, const AdjustmentFeedback& fb, const control::Plan& control) {
  // rhp: the state the previous solution predicted for now (the nominal plan's before the first solve);
  // mpc: that prediction plus the filtered innovation per quantity (gain 1 = measured alone, 0 = predicted)
  const control::CentroidalSample s = control.centroidal.at(t);
  const Eigen::Vector3d k = p_.mode == AdjustMode::Rhp ? Eigen::Vector3d::Zero()
                            : tick_ == 0                ? Eigen::Vector3d::Ones()
                                                        : p_.feedback_gain;
  adjustment::MpcState state;
  state.com = s.com + k[0] * innovation_[0];
  state.com_vel = s.com_vel + k[1] * innovation_[1];
  state.ang_mom = s.ang_mom + k[2] * innovation_[2];
  state.external_force = external_force_ = disturbance_.take();
  state.external_torque = fb.external_torque;
  return state;
}

int Adjustment::iterations(double t) const {
  const bool injected = t >= p_.inject_failures_from && t < p_.inject_failures_from + p_.inject_failures_for;
  return injected ? 0 : p_.mpc.max_iterations;
}

double Adjustment::step(double t, const AdjustmentFeedback& fb, const control::Plan& nominal, control::Plan& control) {
  disturbance_.add(fb.external_force);
  filterInnovation(t, fb, control);
  const bool period = tick_ % ticks_per_solve_ == 0;
  double ms = 0;
  if (async_) {
    if (const adjustment::MpcSolution* sol = async_->ready()) {  // late or not: it applies from now on
      apply(*sol, async_->time(), t, async_->nominal(), control);
      timing_.add(async_->solveMs());
    }
    due_ = due_ || period;
    if (due_ && !async_->busy()) {  // a solve that overran its period is followed by the next at once
      async_->request(t, initialState(t, fb, control), iterations(t), nominal, control.feet);
      due_ = false;
    }
  } else if (period) {
    const auto t0 = std::chrono::steady_clock::now();
    const adjustment::MpcState state = initialState(t, fb, control);
    mpc_.setMaxIterations(iterations(t));
    apply(mpc_.solve(t, state, nominal, control.feet), t, t, nominal, control);
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    timing_.add(ms);
  }
  ++tick_;
  return ms;
}

void Adjustment::apply(const adjustment::MpcSolution& sol, double t_solve, double t_now, const control::Plan& nominal,
                       control::Plan& control) {
  failed_solves_ += sol.ok ? 0 : 1;
  // adjusted landings of the steps that have not landed yet (a failed solve changes none)
  for (int i = 0; i < 2 && sol.ok; ++i) {
    const int idx = sol.landing_step[i];
    auto& steps = control.feet[i].steps;
    if (idx < 0 || idx >= static_cast<int>(steps.size()) || steps[idx].t_on <= t_now) continue;
    steps[idx].position = sol.landing[i];
    const double d = (sol.landing[i] - nominal.feet[i].steps[idx].position).head<2>().norm();
    if (d > max_adjustment_) {
      max_adjustment_ = d;
      max_adjustment_at_ = {{"t_s", t_solve}, {"foot", i == 0 ? "left" : "right"}, {"step", idx}};
    }
  }
  // centroidal references for the control layer: the NMPC's predicted (mpc) or integrated (rhp) trajectory
  auto& ref = control.centroidal;
  const int N = static_cast<int>(sol.com.size()) - 1;
  ref.t0 = t_solve, ref.dt = p_.mpc.sampling_time;
  ref.samples.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    // the height stays the nominal one: the IK's root-height task is hard, and a few millimetres of NMPC height
    // drift straighten the knees into an infeasible IK
    const control::CentroidalSample nominal_k = nominal.centroidal.at(t_solve + k * ref.dt);
    ref.samples[k].com << sol.com[k].head<2>(), nominal_k.com.z();
    ref.samples[k].com_vel << sol.com_vel[k].head<2>(), nominal_k.com_vel.z();
    ref.samples[k].ang_mom = sol.ang_mom[k];
    ref.samples[k].zmp = sol.zmps[std::min(k, N - 1)];
  }
}

void Adjustment::finish() {
  if (!async_) return;
  async_->wait();
  if (async_->ready()) timing_.add(async_->solveMs());
}

void Adjustment::addSummary(nlohmann::json& s) const {
  s["solver_failures"] = mpc_.failures();
  s["max_step_adjustment_m"] = max_adjustment_;
  s["max_step_adjustment_at"] = max_adjustment_at_;
  const auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  s["mpc_feedback"] = {{"gains", vec(p_.mode == AdjustMode::Rhp ? Eigen::Vector3d::Zero() : p_.feedback_gain)},
                       {"filter_time_s", vec(p_.feedback_filter_time)}};
  s["mpc_problem"] = {{"variables", mpc_.variables()}, {"constraints", mpc_.constraints()},
                      {"jacobian_nonzeros", mpc_.jacobianNonzeros()}, {"hessian_nonzeros", mpc_.hessianNonzeros()}};
}

}  // namespace stylewalk::walking
