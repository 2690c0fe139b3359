#pragma once
// A robot motion: base pose and joint positions at a fixed rate (the retargeting's output), with the operations
// the dataset needs: mirroring and the robot motion log.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stylewalk/robot/Joints.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::mocap {

struct RobotMotion {
  double rate = 0;  // Hz
  std::vector<Eigen::Vector3d> base_position;
  std::vector<Eigen::Quaterniond> base_orientation;
  std::vector<robot::JointVector> joints;  // paper order
  std::vector<int> contact;                // sole corner holding the contact point (Retargeter::soleCorners order)
  int size() const { return static_cast<int>(joints.size()); }
  double duration() const { return size() > 1 ? (size() - 1) / rate : 0.0; }
};

// Left/right mirror through the sagittal (x-z) plane of the world. The joint map pairs l_/r_ joints and gives
// each joint's sign, found from the model's joint axes at the zero posture: a mirrored joint turns about the
// reflected axis with the opposite handedness.
class Mirror {
 public:
  explicit Mirror(robot::RobotModel& model);
  RobotMotion operator()(const RobotMotion& m) const;
  robot::JointVector joints(const robot::JointVector& s) const;
  int partner(int j) const { return partner_[j]; }
  double sign(int j) const { return sign_[j]; }

 private:
  std::array<int, robot::kJoints> partner_;
  robot::JointVector sign_;
};

// The motion played backwards: the same poses in the opposite order (velocities change sign).
RobotMotion timeReversed(const RobotMotion& m);

// The motion as the project's tick log (t, base_x .. base_qz, s_<joint>), readable by `stylewalk render`.
void writeMotionLog(const std::filesystem::path& file, const RobotMotion& m);
// Any such log (a retargeted motion, `generate`'s, a closed-loop run's measured joints) back as a motion sampled
// at `rate` Hz (the nearest earlier row), from `start` s of column t; a run's motion ends where it fell (its
// column `fallen`). `joints`: the joint columns' prefix (a run's log also has its references, sref_, and the
// nominal posture, posture_). Throws io::InputError for a missing column or fewer than two rows.
RobotMotion readMotionLog(const std::filesystem::path& file, double rate, double start = 0, const std::string& joints = "s_");

}  // namespace stylewalk::mocap
