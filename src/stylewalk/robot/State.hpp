#pragma once
// What a controller reads from a robot, simulated or real, and the ground truth a simulation adds for evaluation:
// plain structs, no simulator in them.
#include <Eigen/Geometry>

#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::robot {

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

// What the controller gets. F/T wrench = the wrench the distal side (foot, arm) exerts on the proximal side,
// in the sensor frame about its origin; for a foot that is the ground reaction, in the sole frame.
struct Sensors {
  double t = 0;
  robot::JointVector s = robot::JointVector::Zero();  // encoders
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), acc = Eigen::Vector3d::Zero();  // base IMU, IMU frame
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();           // world_R_imu
  Wrench l_foot, r_foot, l_arm, r_arm;
};

// Ground truth for evaluation and logging.
struct TrueState {
  double t = 0;
  Eigen::Vector3d base_pos = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_quat = Eigen::Quaterniond::Identity();
  robot::Vector6d base_twist = robot::Vector6d::Zero();  // mixed, see RobotModel
  robot::JointVector s = robot::JointVector::Zero(), ds = robot::JointVector::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d l_contact_force = Eigen::Vector3d::Zero(), r_contact_force = Eigen::Vector3d::Zero();  // world
  int l_contacts = 0, r_contacts = 0;
};

}  // namespace stylewalk::robot
