#pragma once
// A model-based plan source (no network): a scripted footstep sequence (forward, a turn, lateral steps, stop)
// with fixed timings, and CoM/ZMP references from the linear inverted pendulum through its divergent
// component of motion (DCM): the ZMP is piecewise linear between the stance feet, the DCM is its bounded
// backward solution xi = omega * integral of e^(-omega (tau - t)) zmp(tau), and the CoM follows
// cdot = omega (xi - c) from the robot's initial CoM.
#include "stylewalk/control/Plan.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::generation {

struct SimplePlannerParams {
  int forward_steps = 22;          // swings walking straight
  double step_length = 0.14;       // m the walking frame advances per forward swing
  double turn_angle = M_PI / 2;    // rad, + = left
  double turn_per_step = M_PI / 12;
  double turn_step_length = 0.04;  // m of forward motion per turning swing
  int lateral_steps = 5;           // lateral steps to the left (each: lead foot out, other foot follows)
  double lateral_step = 0.05;      // m per lateral step
  double swing_time = 0.6, double_support_time = 0.2;  // s
  double initial_wait = 1.5, final_wait = 2.0;          // s of double support before and after
  double com_height = 0.70;        // m (the authors' MPC reference)
  double sample_time = 0.01;       // s, sampling of the centroidal references
  static SimplePlannerParams fromConfig(io::Config& c);
};

struct SimplePlan {
  control::Plan plan;
  double end_time = 0;                 // s, when the robot stands still at the end
  Eigen::Vector2d final_base_xy;       // where the base should be then (same offset from the feet as at t = 0)
  int swings = 0;
  Eigen::Isometry3d start_base = Eigen::Isometry3d::Identity();  // base pose at t = 0 (planFromStandingPosture)
};

// soles: the initial sole poses (flat on the ground); com0, base0: initial CoM and base position.
SimplePlan planSimpleWalk(const SimplePlannerParams& p, const Eigen::Isometry3d soles[2], const Eigen::Vector3d& com0,
                          const Eigen::Vector3d& base0, const robot::JointVector& posture);

// The plan from the robot standing in the initial walking posture with both soles flat at z = 0, as
// sim::Plant::reset puts it.
SimplePlan planFromStandingPosture(const SimplePlannerParams& p, const robot::MjModelPtr& model);

}  // namespace stylewalk::generation
