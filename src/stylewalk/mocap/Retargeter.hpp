#pragma once
// Whole-body geometric retargeting (Darvish et al. 2019; paper III-A): per frame a QP-based IK that matches the
// robot link orientations to the mapped human segment orientations (per-link weights), within the joint
// limits and with the shoulder rolls bounded away from the torso (paper: "we constrain the shoulder roll
// retargeting to prevent self-collisions"), warm-started from the previous frame. The base orientation is the
// human pelvis'; the base position follows by kinematics from the lowest foot vertex held fixed on the ground,
// so that the stance foot does not slide. The contact vertex is the lowest vertex of the support foot; the
// support passes to the other foot when that foot, after a swing (its lowest vertex above lift_height), reaches
// the ground, or when it is lift_height below the ground (a foot shuffled without a swing). The robot's proportions are not the human's, so in double support the two feet do not reach the
// ground together: with the lowest vertex of both feet, the contact would chatter between them and the free
// foot slide.
#include <array>
#include <ostream>
#include <vector>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/math/QpSolver.hpp"
#include "stylewalk/mocap/Motion.hpp"
#include "stylewalk/mocap/SkeletonMap.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::mocap {

struct RetargetParams {
  double shoulder_roll_min = 0.15;  // rad, lower bound of l/r_shoulder_roll (arms away from the torso)
  int max_iterations = 10;          // Gauss-Newton steps (one QP each) per frame
  double tolerance = 1e-4;          // rad, stop when the joint step is smaller (infinity norm)
  double damping = 1e-4;            // weight of the step size (Levenberg-Marquardt), per rad^2
  // m, the sole rectangle whose corners are the contact vertices, centred on the sole frame; 0: the model's
  // foot box (robot::RobotModel::soleHalfSize, twice)
  double foot_length = 0;
  double foot_width = 0;
  double lift_height = 0.02;        // m, above: the foot swings; below minus this: it takes the support anyway
  // The support foot keeps the yaw it had when it took the support (the human pivots on the ground when
  // turning on the spot; the robot's foot would slide): its target yaw is held and its weight multiplied by
  // this (0 = off, the human's foot orientation throughout).
  double stance_yaw_weight = 10.0;
  // Reads [mocap.retarget]; throws io::InputError naming a key out of range.
  static RetargetParams fromConfig(io::Config& c);
};

// Orientation targets of the robot links (kLinkNames order), world, with their IK weights.
struct LinkTargets {
  std::array<Eigen::Matrix3d, kLinks> R;
  std::array<double, kLinks> weight;
};

// The targets at `rate` Hz (T_DNN = 20 ms at 50 Hz): slerp between the two nearest source frames.
std::vector<LinkTargets> resample(const std::vector<LinkTargets>& t, double source_rate, double rate);

class Retargeter {
 public:
  Retargeter(robot::MjModelPtr model, const RetargetParams& p);

  // Targets of one human frame: anatomical frames times the links' rest orientations (weights of `map`).
  LinkTargets targets(const SkeletonMap& map, const BvhSkeleton& skeleton, const SkeletonPose& pose) const;
  // Joint positions that best match `t` (base orientation = t.R[0]), from `s0`.
  robot::JointVector solveJoints(const LinkTargets& t, const robot::JointVector& s0);
  // A whole clip: joints per frame, then the base position from the lowest-vertex contact. `start_xy` places
  // the first frame (the human pelvis); `progress` (nullptr: none) gets a progress bar.
  RobotMotion retarget(const std::vector<LinkTargets>& frames, double rate, const Eigen::Vector2d& start_xy,
                       std::ostream* progress = nullptr);

  // The 8 sole corners (left 0-3, right 4-7; bit 0: front, bit 1: left side) relative to the base position,
  // world axes.
  std::array<Eigen::Vector3d, 8> soleCorners(const Eigen::Quaterniond& base, const robot::JointVector& s);
  // Which foot supports and which swing. update() takes the corners of soleCorners() and the base position
  // with the current contact point, and returns the new contact corner (the lowest of the support foot).
  static constexpr int kLeftFoot = 9, kRightFoot = 12;  // in kLinkNames
  static_assert(kLinkNames[kLeftFoot] == "l_foot" && kLinkNames[kRightFoot] == "r_foot");
  void holdStanceYaw(LinkTargets& t, int foot, double yaw) const;
  struct Support {
    int contact = -1;                 // corner 0-7, -1 before the first frame
    std::array<bool, 2> swinging{};  // since its last support
    int update(const std::array<Eigen::Vector3d, 8>& c, const Eigen::Vector3d& base, double lift_height);
  };
  const std::array<Eigen::Matrix3d, kLinks>& restOrientations() const { return rest_; }
  const RetargetParams& params() const { return p_; }
  robot::RobotModel& model() { return model_; }

 private:
  RetargetParams p_;
  robot::RobotModel model_;
  std::array<robot::Frame, kLinks> frames_;
  std::array<Eigen::Matrix3d, kLinks> rest_;  // link orientations in the zero posture, identity base
  std::array<robot::Frame, 2> soles_;
  robot::JointVector lower_, upper_;
  math::QpProblem qp_;
  math::QpSolver solver_;
  robot::Jacobian J_;
};

}  // namespace stylewalk::mocap
