#include "stylewalk/estimation/MomentumObserver.hpp"

#include <stdexcept>

namespace stylewalk::estimation {

MomentumObserver::MomentumObserver(double time_constant, int window, double tau, Eigen::Vector3d gravity)
    : tau_(tau), gravity_(std::move(gravity)) {
  if (!(time_constant > 0) || window < 1 || tau < 0)
    throw std::invalid_argument("MomentumObserver: time constant > 0, window >= 1 and tau >= 0 required");
  gain_ = 1.0 / time_constant;
  forces_.assign(window, Eigen::Vector3d::Zero());
}

const Eigen::Vector3d& MomentumObserver::step(const Eigen::Vector3d& com_vel, const Eigen::Vector3d& feet_force,
                                              double mass, double dt) {
  const int w = static_cast<int>(forces_.size());
  Eigen::Vector3d& slot = forces_[samples_ % w];
  force_sum_ += feet_force - slot;
  slot = feet_force;
  ++samples_;
  const Eigen::Vector3d average = force_sum_ / std::min<long>(samples_, w);
  if (!started_) {
    v0_ = com_vel, force_ = average, started_ = true;
    return r_;
  }
  force_ += dt / (tau_ + dt) * (average - force_);
  integral_ += dt * (gravity_ + force_ / mass + r_);
  r_ = gain_ * (com_vel - v0_ - integral_);
  return r_;
}

}  // namespace stylewalk::estimation
