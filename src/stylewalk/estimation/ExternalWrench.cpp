#include "stylewalk/estimation/ExternalWrench.hpp"

namespace stylewalk::estimation {

ExternalWrenchParams ExternalWrenchParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("estimation");
  ExternalWrenchParams p;
  const std::string source = g.string("external_force_source", "momentum");
  if (source == "arm_ft") {
    p.source = Source::ArmFt;
  } else if (source != "momentum") {
    throw io::InputError("config " + c.origin() + ": key '" + g.full("external_force_source") +
                         "': must be 'momentum' or 'arm_ft', got '" + source + "'");
  }
  p.arm_filter_time = g.number("external_force_filter_time", p.arm_filter_time, 0, 1);
  p.observer_time = g.number("momentum_observer_time", p.observer_time, 0.004, 1);
  return p;
}

ExternalWrenchEstimator::ExternalWrenchEstimator(const ExternalWrenchParams& p, int window, double tau, double mass,
                                                 double dt)
    : p_(p), mass_(mass), dt_(dt), observer_(p.observer_time, window, tau) {}

Eigen::Vector3d ExternalWrenchEstimator::addToMean(const Eigen::Vector3d& mean, const Eigen::Vector3d& sample) const {
  return (mean * bias_samples_ + sample) / (bias_samples_ + 1);
}

void ExternalWrenchEstimator::step(const WrenchReadings& r, bool learning, bool settled) {
  // Arm F/T: the wrench the arm applies on the shoulder; minus its standing value (the arm's weight), the rest is
  // what the environment applies on the arm, low-passed (the arm's own inertial forces ring at the servo
  // frequency after a push).
  const double a = dt_ / (p_.arm_filter_time + dt_);
  for (int k = 0; k < 2; ++k) {
    arm_world_[k] = r.arm_frame[k].linear() * r.arm_force[k];
    if (learning) {
      if (settled) arm_bias_[k] = addToMean(arm_bias_[k], arm_world_[k]);
      continue;
    }
    const Eigen::Vector3d f = (arm_world_[k] - arm_bias_[k]) / mass_;
    arm_force_[k] += a * (f - arm_force_[k]);
  }
  const Eigen::Vector3d feet = r.sole_rotation[0] * r.foot_force[0] + r.sole_rotation[1] * r.foot_force[1];
  const Eigen::Vector3d o = observer_.step(r.com_velocity, feet, mass_, dt_);
  if (learning && settled) {
    // standing still: what the observer sees is the F/T sensors' bias (and model mismatch), not a push
    observer_bias_ = addToMean(observer_bias_, o);
    observed_.setZero();
  } else {
    // horizontal only: the vertical part carries the foot F/T bias drift and is not a push
    observed_ = {o.x() - observer_bias_.x(), o.y() - observer_bias_.y(), 0.0};
  }
  if (learning && settled) ++bias_samples_;
  force_ = p_.source == ExternalWrenchParams::Source::Momentum ? observed_ : Eigen::Vector3d(arm_force_[0] + arm_force_[1]);
}

Eigen::Vector3d ExternalWrenchEstimator::torque(const WrenchReadings& r) const {
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int k = 0; k < 2 && p_.source == ExternalWrenchParams::Source::ArmFt; ++k)
    torque += (r.arm_frame[k].translation() - r.com).cross(arm_force_[k]);
  return torque;
}

}  // namespace stylewalk::estimation
