#include "stylewalk/estimation/LeggedOdometry.hpp"

#include <algorithm>

#include "stylewalk/math/SO3.hpp"

namespace stylewalk::estimation {

LeggedOdometry::LeggedOdometry(robot::MjModelPtr model) : model_(std::move(model)) {
  soles_[0] = model_.frame("l_sole");
  soles_[1] = model_.frame("r_sole");
}

void LeggedOdometry::update(const robot::JointVector& s, int anchor, const Eigen::Isometry3d& anchor_pose,
                            const Eigen::Matrix3d& imu) {
  model_.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), s);
  const Eigen::Isometry3d sole_in_base = model_.framePose(soles_[anchor]);
  const Eigen::Matrix3d R_kin = anchor_pose.linear() * sole_in_base.linear().transpose();
  base_.linear() = math::rotZ(math::yawOf(R_kin)) * math::rotZ(-math::yawOf(imu)) * imu;
  base_.translation() = anchor_pose.translation() - base_.linear() * sole_in_base.translation();
  model_.setState(base_.translation(), Eigen::Quaterniond(base_.linear()), s);
  s_ = s;
  anchor_ = anchor;
}

void LeggedOdometry::updateVelocity(double dt, int window, double tau, const Eigen::Vector3d& gyro,
                                    const robot::JointVector* ds) {
  window = std::clamp(window, 1, kHistory - 1);
  s_history_[samples_ % kHistory] = s_;
  const double a = dt / (tau + dt);
  if (samples_ >= window) fd_ds_ += a * ((s_ - s_history_[(samples_ - window) % kHistory]) / (window * dt) - fd_ds_);
  const robot::JointVector& joint_vel = ds ? *ds : fd_ds_;
  const Eigen::Vector3d omega = base_.linear() * gyro;
  twist_.tail<3>() += a * (omega - twist_.tail<3>());
  model_.frameJacobian(soles_[anchor_], J_);  // mixed: the first three columns are the identity
  twist_.head<3>() = -(J_.block<3, 3>(0, 3) * twist_.tail<3>() + J_.block<3, robot::kJoints>(0, 6) * joint_vel);
  ++samples_;
  model_.setState(base_.translation(), Eigen::Quaterniond(base_.linear()), twist_, s_, joint_vel);
  const robot::Vector6d h = model_.centroidalMomentum() / model_.totalMass();
  com_vel_ = h.head<3>(), ang_mom_ = h.tail<3>();
}

}  // namespace stylewalk::estimation
