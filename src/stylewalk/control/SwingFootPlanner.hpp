#pragma once
// Swing-foot trajectories (paper III-C, "minimum acceleration planner"): position splines from lift-off to
// touchdown with an apex of `step_height` above the higher of the two contacts at `apex_fraction` of the swing,
// SO(3) geodesic interpolation of the orientation, zero velocity at lift-off and touchdown. When the landing
// pose or time of the current swing changes, it replans from the current position, velocity (and, for
// min-jerk, acceleration), so the trajectory has no jump; after the apex it only descends, whatever the new
// landing time.
#include <Eigen/Geometry>

#include "stylewalk/control/Plan.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/math/Spline.hpp"

namespace stylewalk::control {

struct SwingFootParams {
  double step_height = 0.035;   // m (reference implementation)
  double apex_fraction = 0.5;   // apex time as a fraction of the swing
  math::SplineOrder order = math::SplineOrder::MinAcceleration;  // "min_acceleration" | "min_jerk"
  static SwingFootParams fromConfig(io::Config& c);
};

struct FootState {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero(), angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();
  bool in_contact = true;
};

class SwingFootPlanner {
 public:
  explicit SwingFootPlanner(SwingFootParams p = {}) : p_(p) {}
  // The desired foot state at time t for the contact sequence (which may change between calls).
  const FootState& step(const ContactSequence& contacts, double t);
  int replans() const { return replans_; }

 private:
  void plan(const Footstep& from_contact, const Footstep& landing, double t);

  SwingFootParams p_;
  FootState state_;
  math::Spline axis_[3], angle_;
  Eigen::Matrix3d R0_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d phi_ = Eigen::Vector3d::Zero();  // rotation from R0_ to the landing orientation (in R0_)
  Footstep target_;
  double t_apex_ = 0;  // apex time of the current plan
  int replans_ = 0;
  bool planned_ = false;
};

}  // namespace stylewalk::control
