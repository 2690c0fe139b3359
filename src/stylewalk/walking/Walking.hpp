#pragma once
// The walking stack for `stylewalk walk`: a plan source (for now the model-based SimplePlanner) feeding the
// trajectory control layer, with legged odometry and the foot F/T ZMP as feedback.
#include "stylewalk/control/TrajectoryController.hpp"
#include "stylewalk/estimation/LeggedOdometry.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/walking/Runner.hpp"

namespace stylewalk::walking {

struct WalkingParams {
  generation::SimplePlannerParams planner;
  control::TrajectoryControlParams control;
  double min_foot_force = 20.0;  // N: a foot below this is not used for the ZMP
  static WalkingParams fromConfig(io::Config& c);
};

class SimpleWalking : public Controller {
 public:
  // model: the controller's own copy of the robot description; control_dt: the tick.
  SimpleWalking(robot::MjModelPtr model, const WalkingParams& p, double control_dt);

  void step(const sim::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) override;
  std::vector<std::string> logColumns() const override;
  void logValues(double* out) const override;
  void addSummary(nlohmann::json& summary, const sim::TrueState& end) const override;

  const generation::SimplePlan& plan() const { return plan_; }
  double duration() const { return plan_.end_time; }
  const math::QpProblem& lastIkProblem() const { return control_.ik().lastProblem(); }

 private:
  int anchorFoot(double t) const;

  WalkingParams p_;
  double dt_;
  generation::SimplePlan plan_;
  estimation::LeggedOdometry odometry_;
  control::TrajectoryController control_;
  control::ControlFeedback feedback_;
  const control::ControlOutput* out_ = nullptr;
};

}  // namespace stylewalk::walking
