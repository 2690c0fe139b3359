#include "stylewalk/adjustment/StepTiming.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stylewalk::adjustment {

namespace {
constexpr int kVars = 5;  // u_x, u_y, tau, b_x, b_y
constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Vector2d range(io::ConfigGroup& g, const std::string& lo, const std::string& hi, Eigen::Vector2d def,
                      double limit) {
  const Eigen::Vector2d r(g.number(lo, def[0], -limit, limit), g.number(hi, def[1], -limit, limit));
  if (r[0] > r[1]) throw io::InputError("config " + g.origin() + ": key '" + g.full(lo) + "' exceeds '" + g.full(hi) + "'");
  return r;
}
}  // namespace

StepTimingParams StepTimingParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("adjustment.step_timing");
  StepTimingParams p;
  p.enabled = g.boolean("enabled", p.enabled);
  p.step_scale = g.number("step_scale", p.step_scale, 1e-3, 1);
  p.timing_scale = g.number("timing_scale", p.timing_scale, 1e-3, 1);
  p.offset_scale = g.number("offset_scale", p.offset_scale, 1e-4, 1);
  p.dcm_deadband = g.number("dcm_deadband", p.dcm_deadband, 0, 0.5);
  p.filter_time = g.number("filter_time", p.filter_time, 0, 1);
  p.min_swing_time = g.number("min_swing_time", p.min_swing_time, 0.05, 2);
  p.freeze_time = g.number("freeze_time", p.freeze_time, 0, 0.5);
  p.swing_speed = g.number("swing_speed", p.swing_speed, 0.1, 10);
  p.hysteresis_position = g.number("hysteresis_position", p.hysteresis_position, 0, 0.1);
  p.hysteresis_time = g.number("hysteresis_time", p.hysteresis_time, 0, 0.1);
  p.reach_x = range(g, "reach_x_min", "reach_x_max", p.reach_x, 1.0);
  p.reach_y = range(g, "reach_y_min", "reach_y_max", p.reach_y, 1.0);
  return p;
}

StepTiming::StepTiming(StepTimingParams p) : p_(p), qp_(kVars, 2, 4), solver_(kVars, 2, 4) {}

bool StepTiming::solve(const StepTimingInput& in, const Eigen::Vector2d& dcm, const control::Footstep& stance,
                       const control::Footstep& landing, double t_min, double t_max) {
  const Eigen::Vector2d u0 = stance.position.head<2>(), u_nom = landing.position.head<2>();
  const double tau_nom = std::exp(in.omega * (landing.t_on - in.t));
  const Eigen::Vector2d b_nom = u0 + (in.dcm_ref - u0) * tau_nom - u_nom;  // the plan's offset at touchdown
  const double w_u = 1 / (p_.step_scale * p_.step_scale), w_b = 1 / (p_.offset_scale * p_.offset_scale);
  const double s_tau = in.omega * p_.timing_scale * tau_nom, w_tau = 1 / (s_tau * s_tau);
  qp_.H.setZero();
  qp_.H.diagonal() << 2 * w_u, 2 * w_u, 2 * w_tau, 2 * w_b, 2 * w_b;
  qp_.g << -2 * w_u * u_nom, -2 * w_tau * tau_nom, -2 * w_b * b_nom;
  // u + b - (xi - u0) tau = u0                                                      (DCM evolution)
  qp_.A.setZero();
  qp_.A.block<2, 2>(0, 0).setIdentity();
  qp_.A.block<2, 2>(0, 3).setIdentity();
  qp_.A.col(2) = -(dcm - u0);
  qp_.b = u0;
  // reach: in the stance sole's frame, forward and away from the stance foot; it always holds the plan's landing
  const Eigen::Matrix2d R = stance.pose().linear().topLeftCorner<2, 2>();
  const Eigen::Vector2d fwd = R.col(0), side = (in.left_swings ? 1.0 : -1.0) * R.col(1);
  const Eigen::Vector2d axes[2] = {fwd, side}, reach[2] = {p_.reach_x, p_.reach_y};
  qp_.C.setZero();
  for (int k = 0; k < 2; ++k) {
    const double planned = axes[k].dot(u_nom - u0), origin = axes[k].dot(u0);
    qp_.C.block<1, 2>(2 * k, 0) = axes[k].transpose(), qp_.d[2 * k] = std::max(reach[k][1], planned) + origin;
    qp_.C.block<1, 2>(2 * k + 1, 0) = -axes[k].transpose(), qp_.d[2 * k + 1] = -(std::min(reach[k][0], planned) + origin);
  }
  qp_.lower.setConstant(-kInf), qp_.upper.setConstant(kInf);
  qp_.upper[2] = std::exp(in.omega * t_max), qp_.lower[2] = std::min(std::exp(in.omega * t_min), qp_.upper[2]);
  return solver_.solve(qp_) == math::QpStatus::Optimal;
}

StepTimingResult StepTiming::step(const StepTimingInput& in, const control::Footstep* stance_step,
                                  const control::Footstep* landing_step) {
  const Eigen::Vector2d raw = in.com + in.com_vel / in.omega - in.dcm_ref;
  const double a = started_ ? in.dt / (in.dt + p_.filter_time) : 1.0;
  error_ += a * (raw - error_);
  started_ = true;
  if (!stance_step || !landing_step) return {};
  const control::Footstep &stance = *stance_step, &landing = *landing_step;
  StepTimingResult r{landing.position.head<2>(), landing.t_on, false};
  const double remaining = std::min(landing.t_on, in.latest) - in.t, e = error_.norm();
  if (remaining <= p_.freeze_time || e <= p_.dcm_deadband) return r;
  const Eigen::Vector2d dcm_used = in.dcm_ref + error_ * (1 - p_.dcm_deadband / e);
  // the swing foot's speed bounds how soon it can land; the landing's distance is known after the solve
  const double soonest = std::max(in.lift_off + p_.min_swing_time - in.t, p_.freeze_time);
  double t_min = std::max(soonest, (r.landing - in.swing_foot).norm() / p_.swing_speed);
  for (int pass = 0; pass < 2; ++pass) {
    if (!solve(in, dcm_used, stance, landing, std::min(t_min, remaining), remaining)) {
      ++failures_;
      return r;
    }
    const double needed = (solver_.solution().head<2>() - in.swing_foot).norm() / p_.swing_speed;
    if (needed <= t_min + 1e-3) break;
    t_min = needed;
  }
  const Eigen::VectorXd& x = solver_.solution();
  r.landing = x.head<2>();
  r.t_on = in.t + std::log(std::max(x[2], 1.0)) / in.omega;
  r.adapted = true;
  return r;
}

}  // namespace stylewalk::adjustment
