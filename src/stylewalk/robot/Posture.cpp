#include "stylewalk/robot/Posture.hpp"

#include <cmath>

namespace stylewalk::robot {

JointVector initialPosture() {
  JointVector s;
  s << -0.109, 0.013, 0.064, -0.103, -0.100, -0.008,  // left leg
      -0.123, 0.031, 0.076, -0.085, -0.094, -0.035,   // right leg (r_ankle_roll sign corrected)
      0.158, 0.003, -0.005,                           // torso pitch, roll, yaw
      0.0, -0.002, 0.044,                             // neck
      -0.027, 0.100, -0.202, 0.039,                   // left arm
      -0.031, 0.100, -0.206, -0.003;                  // right arm
  return s;
}

Eigen::Isometry3d standingBasePose(RobotModel& model, const JointVector& s) {
  model.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), s);
  const Eigen::Isometry3d l = model.framePose(model.frame("l_sole"));
  const Eigen::Isometry3d r = model.framePose(model.frame("r_sole"));
  const Eigen::Vector3d normal = (l.linear().col(2) + r.linear().col(2)).normalized();
  const Eigen::Quaterniond level = Eigen::Quaterniond::FromTwoVectors(normal, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d heading = level * (l.linear().col(0) + r.linear().col(0));
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(-std::atan2(heading.y(), heading.x()), Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.linear() = (yaw * level).toRotationMatrix();
  H.translation() = -(H.linear() * (0.5 * (l.translation() + r.translation())));
  return H;
}

}  // namespace stylewalk::robot
