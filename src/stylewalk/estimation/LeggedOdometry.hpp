#pragma once
// Base pose from the joint encoders, the base IMU and a foot assumed fixed on the ground (the stance foot):
// the base tilt (roll, pitch) comes from the IMU, its yaw and position from the kinematics of the stance
// foot, whose sole origin is held at its known position. A stance foot rolling over its edge thus shows up
// as a tilted base, which the kinematics alone could not see. The CoM and soles follow from that base.
#include <array>

#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::estimation {

class LeggedOdometry {
 public:
  explicit LeggedOdometry(robot::MjModelPtr model);
  // anchor: 0 = l_sole, 1 = r_sole; anchor_pose: its world pose; imu: world_R_base from the base IMU.
  void update(const robot::JointVector& s, int anchor, const Eigen::Isometry3d& anchor_pose,
              const Eigen::Matrix3d& imu);

  // Centroidal velocity: joint velocities from finite differences of the encoders over the last `window`
  // ticks (their quantisation makes one-tick differences useless: 3.8e-4 rad / 2 ms = 0.19 rad/s), the base
  // angular velocity from the gyro (imu_gyro: root_link frame), both low-passed (first order, time constant
  // tau), and the base linear velocity from the anchor foot at rest (J_foot nu = 0, linear rows). Differencing
  // the IMU orientation instead turns its noise (2 mrad) into 0.1 m/s of CoM velocity noise.
  // CoM velocity and angular momentum per unit mass. `ds`, if given (the Kalman filter's joint velocities), is
  // used instead of the finite differences, which are still computed (fdJointVelocity, for comparison).
  void updateVelocity(double dt, int window, double tau, const Eigen::Vector3d& gyro,
                      const robot::JointVector* ds = nullptr);
  const robot::JointVector& fdJointVelocity() const { return fd_ds_; }
  const Eigen::Vector3d& comVelocity() const { return com_vel_; }
  const Eigen::Vector3d& angularMomentum() const { return ang_mom_; }  // about the CoM, per unit mass

  const Eigen::Isometry3d& base() const { return base_; }
  Eigen::Isometry3d frame(const robot::Frame& f) const { return model_.framePose(f); }
  robot::Frame frameId(std::string_view name) const { return model_.frame(name); }
  Eigen::Vector3d com() const { return model_.comPosition(); }
  Eigen::Isometry3d sole(int k) const { return model_.framePose(soles_[k]); }

 private:
  robot::RobotModel model_;
  robot::Frame soles_[2];
  static constexpr int kHistory = 64;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  robot::JointVector s_ = robot::JointVector::Zero();
  int anchor_ = 0;
  robot::Jacobian J_ = robot::Jacobian::Zero();
  std::array<robot::JointVector, kHistory> s_history_;
  long samples_ = 0;
  robot::Vector6d twist_ = robot::Vector6d::Zero();
  robot::JointVector fd_ds_ = robot::JointVector::Zero();
  Eigen::Vector3d com_vel_ = Eigen::Vector3d::Zero(), ang_mom_ = Eigen::Vector3d::Zero();
};

}  // namespace stylewalk::estimation
