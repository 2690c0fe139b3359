#pragma once
// External force from the centroidal momentum balance (a first-order momentum observer, De Luca & Mattone
// 2005, on the linear part of the centroidal dynamics): m dv/dt = m g + sum of foot forces + f_ext, so
//   r = K (v - v0 - integral(g + F_feet/m + r) dt)
// converges to f_ext/m with time constant 1/K, without differentiating the (noisy) CoM velocity. It sees
// every external force, wherever it acts (chest, arms), unlike the arm F/T sensors. The CoM velocity it is
// fed comes from a `window`-tick finite difference and a first-order low-pass (tau); the foot forces pass
// through the same moving average and low-pass, so that both carry the same lag and their difference does
// not show the robot's own accelerations as a push.
#include <vector>

#include <Eigen/Core>

#include "stylewalk/math/Constants.hpp"

namespace stylewalk::estimation {

class MomentumObserver {
 public:
  // time_constant: s, 1/K; window: ticks; tau: s; gravity: m/s^2, world.
  MomentumObserver(double time_constant, int window, double tau, Eigen::Vector3d gravity = {0, 0, -math::kGravity});

  // com_vel: m/s; feet_force: sum of the measured ground reactions on the feet, world, N; mass: kg.
  // Returns the external force per unit mass, world, m/s^2.
  const Eigen::Vector3d& step(const Eigen::Vector3d& com_vel, const Eigen::Vector3d& feet_force, double mass,
                              double dt);
  const Eigen::Vector3d& estimate() const { return r_; }

 private:
  double gain_, tau_;
  std::vector<Eigen::Vector3d> forces_;  // the last `window` foot forces (ring)
  long samples_ = 0;
  Eigen::Vector3d force_sum_ = Eigen::Vector3d::Zero(), force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_;
  bool started_ = false;
  Eigen::Vector3d v0_ = Eigen::Vector3d::Zero(), integral_ = Eigen::Vector3d::Zero(), r_ = Eigen::Vector3d::Zero();
};

}  // namespace stylewalk::estimation
