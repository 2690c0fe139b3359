#pragma once
// Velocity-level QP inverse kinematics (paper III-C): the robot velocity nu (6 + 26) is the variable.
//   hard (equalities): both feet SE(3), CoM xy, root height
//   soft (cost):       chest yaw, joint regularisation to a postural
//   limits (bounds):   joint positions (reached in no less than one tick) and joint velocities
// nu is integrated (forward Euler, base on SO(3)) into the joint position references for the robot. The
// kinematics runs on that integrated state, not on the measurements (position-controlled robot).
// A QP failure never throws: the tick falls back to CoM and root as soft tasks, then to zero velocity, and
// is counted.
#include "stylewalk/control/SwingFootPlanner.hpp"
#include "stylewalk/math/QpSolver.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::control {

struct IkParams {
  double foot_kp_linear = 10, foot_kp_angular = 10;  // 1/s
  double com_kp = 5, root_kp = 5;                    // 1/s
  double chest_kp = 5, chest_weight = 50;            // chest yaw (the authors' task)
  double chest_tilt_weight = 50;                      // chest roll and pitch (0 = the authors' yaw-only task)
  double root_tilt_weight = 50;                       // root_link roll and pitch (0 = free, as the authors)
  // root_link yaw towards the feet's mean yaw (0 = free, as the authors: the pelvis then turns about the stance
  // leg by up to 45 deg in a single support of the network's plan; 50 holds it within 15 deg but, with the
  // network's predicted base yaw, the plan's forward walk falls at 20-25 s, docs/results.md)
  double root_yaw_weight = 0;
  double angular_momentum_weight = 10;                // centroidal angular momentum (x, y, z) towards the plan's
  double joint_kp = 5, joint_weight = 1, arm_joint_weight = 2;
  double hip_yaw_joint_weight = 0;  // the hip yaws' (0: joint_weight)
  double limit_gain = 1;                              // share of the distance to a limit allowed per tick
  double max_joint_velocity = 4.18879;                // rad/s (240 deg/s, ergoCub firmware)
  double base_regularisation = 1e-4;                  // keeps the Hessian positive definite
  double fallback_weight = 1e3;                       // CoM/root weight when they become soft
  static IkParams fromConfig(io::Config& c);
};

struct IkTargets {
  FootState feet[2];
  Eigen::Vector2d com_xy = Eigen::Vector2d::Zero(), com_vel_xy = Eigen::Vector2d::Zero();
  double root_z = 0, root_z_vel = 0;
  Eigen::Matrix3d chest = Eigen::Matrix3d::Identity();  // desired chest orientation (its yaw and tilt)
  Eigen::Matrix3d root = Eigen::Matrix3d::Identity();   // desired root orientation (only its tilt is a task)
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // desired, about the CoM, kg m^2/s
  robot::JointVector posture = robot::JointVector::Zero();
  robot::JointVector posture_velocity = robot::JointVector::Zero();  // rad/s, feedforward of a moving posture
};

class QpInverseKinematics {
 public:
  QpInverseKinematics(robot::MjModelPtr model, IkParams p = {});
  void reset(const Eigen::Isometry3d& base, const robot::JointVector& s);
  // Closes the loop on the body tilt: the integrated base keeps its yaw and takes the measured roll and pitch,
  // so the feet tasks see the feet where the tilted robot really has them.
  void setBaseTilt(const Eigen::Matrix3d& measured);
  // Replaces the integrated base pose by an estimated one.
  void setBase(const Eigen::Isometry3d& estimated) { base_ = estimated; }
  // One tick of dt: solves the QP at the current integrated state and integrates its velocity.
  math::QpStatus step(const IkTargets& targets, double dt);

  const robot::JointVector& joints() const { return s_; }
  const Eigen::Isometry3d& base() const { return base_; }
  const robot::DofVector& velocity() const { return nu_; }
  robot::RobotModel& model() { return model_; }  // kinematics at the integrated state
  const robot::RobotModel& model() const { return model_; }
  double totalMass() const { return model_.totalMass(); }
  long failures() const { return failures_; }
  const math::QpProblem& lastProblem() const { return qp_; }  // the QP of the last tick (benchmarks)
  long fallbacks() const { return fallbacks_; }

 private:
  void buildCost(const IkTargets& t);
  // adds w_i (J_w nu - kp log(R_des R'))_i^2 on the world axes i for a frame's orientation
  void addOrientationTask(robot::Frame f, const Eigen::Matrix3d& desired, const Eigen::Vector3d& weights);
  void buildBounds(math::QpProblem& qp, double dt) const;

  IkParams p_;
  robot::RobotModel model_;
  robot::Frame feet_[2], chest_, root_;
  math::QpProblem qp_, soft_qp_;
  math::QpSolver solver_, soft_solver_;
  robot::Jacobian J_;
  robot::ComJacobian Jcom_;
  robot::JointVector s_ = robot::JointVector::Zero(), joint_weights_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
  robot::DofVector nu_ = robot::DofVector::Zero();
  long failures_ = 0, fallbacks_ = 0;
};

}  // namespace stylewalk::control
