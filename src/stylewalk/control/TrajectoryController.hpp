#pragma once
// The trajectory control layer (paper III-C) at 500 Hz: swing-foot planner -> CoM-ZMP controller -> QP-IK ->
// integration into joint position references.
#include "stylewalk/control/ComZmpController.hpp"
#include "stylewalk/control/FootAdmittance.hpp"
#include "stylewalk/control/Plan.hpp"
#include "stylewalk/control/QpInverseKinematics.hpp"
#include "stylewalk/control/SwingFootPlanner.hpp"

namespace stylewalk::control {

struct TrajectoryControlParams {
  SwingFootParams swing;
  ComZmpParams com_zmp;
  IkParams ik;
  FootAdmittanceParams admittance;
  bool measured_tilt = true;   // run the IK at the measured base roll/pitch (else its own integrated ones)
  // run the IK at the estimated base pose (position, yaw and tilt; overrides measured_tilt) instead of its own
  // integrated one. The IK's model is then where the robot is: its CoM task corrects the measured CoM, and a base
  // motion the IK integrated but the robot did not make (the feet pin the base) is not kept. With its own
  // position the IK's CoM drifts 1-2 cm from the real one within a step (docs/design/trajectory-control.md).
  bool estimated_base = true;
  // The chest's roll and pitch target: the nominal posture's (the torso joints of the plan's postural, on the
  // upright root) instead of the initial posture's. The network's torso lean is part of its style; the fixed
  // target holds every style's chest at the standing posture's tilt.
  bool chest_tilt_from_posture = false;
  static TrajectoryControlParams fromConfig(io::Config& c);
};

// Feedback from the estimator for one tick.
struct ControlFeedback {
  Eigen::Vector2d com_xy = Eigen::Vector2d::Zero();  // measured CoM, ground plane
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();     // measured ZMP
  bool zmp_valid = false;                            // false: no foot loaded, the ZMP term is dropped
  FootWrench feet[2];                                // measured foot F/T (ground on foot, sole frame)
  bool feet_valid = false;                           // false: no foot admittance this tick
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // estimated world pose of the base
  bool base_valid = false;
};

// What the layer decided this tick (for logs and tests).
struct ControlOutput {
  robot::JointVector s_ref = robot::JointVector::Zero();
  Eigen::Vector2d com_des = Eigen::Vector2d::Zero(), com_vel_des = Eigen::Vector2d::Zero();
  CentroidalSample reference;
  FootState feet[2];
  math::QpStatus ik_status = math::QpStatus::Optimal;
};

class TrajectoryController {
 public:
  TrajectoryController(robot::MjModelPtr model, TrajectoryControlParams p = {});
  // Starts the integrator at the robot's state; the CoM setpoint starts at its CoM.
  void reset(const Eigen::Isometry3d& base, const robot::JointVector& s);
  const ControlOutput& step(const Plan& plan, double t, const ControlFeedback& fb, double dt);

  const QpInverseKinematics& ik() const { return ik_; }
  int swingReplans() const { return swing_[0].replans() + swing_[1].replans(); }

 private:
  TrajectoryControlParams p_;
  SwingFootPlanner swing_[2];
  ComZmpController com_zmp_;
  QpInverseKinematics ik_;
  robot::RobotModel posture_model_;  // the nominal posture's kinematics (chest_tilt_from_posture)
  robot::Frame chest_;
  FootAdmittance admittance_;
  IkTargets targets_;
  ControlOutput out_;
  double root_minus_com_z_ = 0;
  // initial chest and root orientations without their yaw
  Eigen::Matrix3d chest_tilt_ = Eigen::Matrix3d::Identity(), root_tilt_ = Eigen::Matrix3d::Identity();
};

}  // namespace stylewalk::control
