#pragma once
// Base pose from the joint encoders, the base IMU and a foot assumed fixed on the ground (the stance foot):
// the base tilt (roll, pitch) comes from the IMU, its yaw and position from the kinematics of the stance
// foot, whose sole origin is held at its known position. A stance foot rolling over its edge thus shows up
// as a tilted base, which the kinematics alone could not see. The CoM and soles follow from that base.
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::estimation {

class LeggedOdometry {
 public:
  explicit LeggedOdometry(robot::MjModelPtr model);
  // anchor: 0 = l_sole, 1 = r_sole; anchor_pose: its world pose; imu: world_R_base from the base IMU.
  void update(const robot::JointVector& s, int anchor, const Eigen::Isometry3d& anchor_pose,
              const Eigen::Matrix3d& imu);

  const Eigen::Isometry3d& base() const { return base_; }
  Eigen::Vector3d com() const { return model_.comPosition(); }
  Eigen::Isometry3d sole(int k) const { return model_.framePose(soles_[k]); }

 private:
  robot::RobotModel model_;
  robot::Frame soles_[2];
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
};

}  // namespace stylewalk::estimation
