#pragma once
// The walking stack for `stylewalk walk`: a nominal plan from a NominalSource (the model-based SimplePlanner, or
// the MANN regenerated every delta_DNN: MannNominal), optionally adjusted every T_MPC by the centroidal NMPC
// (Adjustment; `mpc`: fed back the measured centroidal state; `rhp`: fed back its own integrated state, with the
// measured external wrench), tracked by the trajectory control layer, with legged odometry and the foot F/T ZMP
// as feedback.
#include "stylewalk/adjustment/StepTiming.hpp"
#include "stylewalk/control/ContactGate.hpp"
#include "stylewalk/control/TrajectoryController.hpp"
#include "stylewalk/estimation/JointKalmanFilter.hpp"
#include "stylewalk/estimation/LeggedOdometry.hpp"
#include "stylewalk/estimation/ExternalWrench.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/sim/LogPlayback.hpp"
#include "stylewalk/walking/Adjustment.hpp"
#include "stylewalk/walking/MannNominal.hpp"
#include "stylewalk/walking/Controller.hpp"

namespace stylewalk::walking {

enum class PlannerKind { Simple, Mann };
enum class JointVelocitySource { FiniteDifferences, Kalman };

struct WalkingParams {
  PlannerKind planner_kind = PlannerKind::Simple;  // planner.source: "simple" | "mann"
  generation::SimplePlannerParams planner;
  MannPlannerParams mann;
  control::TrajectoryControlParams control;
  adjustment::CentroidalMpcParams mpc;
  AdjustMode adjust = AdjustMode::None;
  adjustment::StepTimingParams step_timing;  // on with adjust "timing" or adjustment.step_timing.enabled
  control::ContactGateParams contact_gate;   // lift-offs (held by default) and early touchdowns from the F/T sensors
  // mpc: initial state = predicted + gain (measured - predicted, low-passed with feedback_filter_time), for CoM
  // position, CoM velocity and angular momentum. The paper feeds back all three (1, 1, 1); raw, that falls within
  // 6 s even with exact velocities (the measured velocity and angular momentum swing within a step far more than
  // the centroidal model's). The mpc experiment feeds back all three through a 0.8 s filter; the default feeds back
  // the CoM position only, with which the network's long walks last longer.
  Eigen::Vector3d feedback_gain = {1.0, 0.0, 0.0};
  Eigen::Vector3d feedback_filter_time = Eigen::Vector3d::Zero();  // s, low-pass of each innovation (Adjustment)
  double min_foot_force = 20.0;          // N: a foot below this is not used for the ZMP
  double velocity_window = 0.02;         // s, span of the finite differences of the centroidal velocity (mpc mode)
  double velocity_filter_time = 0.02;    // s, low-pass after them
  adjustment::DisturbanceParams disturbance;  // the external force given to the NMPC (threshold, max, window mean)
  estimation::ExternalWrenchParams external_wrench;  // where that force comes from (momentum observer or arm F/T)
  // joint velocities of the centroidal velocity (momentum observer, mpc feedback): finite differences of the
  // encoders or the Kalman filters (paper III-D, `kalman`); both run, summary.json compares them with the truth
  JointVelocitySource joint_velocity = JointVelocitySource::FiniteDifferences;
  estimation::JointKalmanParams kalman;  // [estimation.kalman] and the shipped tuning
  // a test hook, not a config key: NMPC solves in [from, from + for) get an iteration limit of 0 and so fail
  double inject_failures_from = 0, inject_failures_for = 0;  // s
  // `--realtime` (not a config key): the NMPC solves in its own thread (AsyncAdjustment) and the MANN's late
  // trajectory is merged when it arrives; false (lockstep): both in the control tick, deterministic
  bool threaded = false;
  static WalkingParams fromConfig(io::Config& c);
};
AdjustMode parseAdjustMode(const std::string& s);    // "none" | "mpc" | "rhp" | "timing"; throws io::InputError
const char* adjustModeName(AdjustMode m);           // its inverse
std::vector<std::string> adjustModeNames();         // every mode's name (the CLI's choices)
PlannerKind parsePlannerKind(const std::string& s);  // "simple" | "mann"; throws io::InputError

class Walking : public Controller {
 public:
  // model: the controller's own copy of the robot description; control_dt: the tick.
  Walking(robot::MjModelPtr model, const WalkingParams& p, double control_dt);

  void step(const robot::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) override;
  void addTimings(io::TimingTable& t) const override;
  std::vector<std::string> logColumns() const override;
  void logValues(double* out) const override;
  void observe(const robot::TrueState& truth) override;  // the joystick tracking (mann)
  void addSummary(nlohmann::json& summary, const robot::TrueState& end) const override;
  void finish() override;  // waits for a running NMPC solve and counts its time (threaded)
  JointVelocityEstimates jointVelocityEstimates() const override {
    return {&kalman_.velocity(), &odometry_.fdJointVelocity()};
  }

  const control::Plan& nominal() const { return nominal_; }
  // A live joystick command (MannNominal; false for the scripted plan).
  bool command(double t, const generation::JoystickInput& in, double ramp) { return source_->command(t, in, ramp); }
  const std::vector<std::string>& styles() { return source_->styles(); }  // of a style-conditioned network
  // The landings from t - 0.5 s to t + 3 s (nominal and followed) and the followed CoM over the next second.
  void preview(double t, sim::PlanPreview& out) const;
  double duration() const { return source_->duration(); }
  const math::QpProblem& lastIkProblem() const { return control_.ik().lastProblem(); }

 private:
  int anchorFoot(double t, const robot::Sensors& sensors);
  void regenerate(double t);  // a changed nominal into the control plan, keeping the NMPC's adjustments
  void estimateExternalWrench(const robot::Sensors& sensors);
  // step timing: the plan's landing back before the tick's regeneration and NMPC (a touchdown that came keeps)
  void restoreLanding(double t);
  void adaptLanding(double t);  // the swinging foot's landing and time from the measured DCM, into control_plan_
  // the adapted step (adapted_) has landed: it is kept, and every contact event after its planned touchdown comes
  // as much earlier and every later step moves as far as it did, in the control plan and (scripted) the nominal;
  // the network's next regeneration brings its own plan back
  void keepAdaptedTouchdown();
  // a swinging foot that reads its landing force early has landed (kept across regenerations, as early_)
  void detectTouchdowns(double t, const double fz[2]);
  template <class Sink>
  void logFields(Sink&& sink) const;  // every log column, into ColumnNames or ColumnValues

  WalkingParams p_;
  double dt_;
  std::unique_ptr<NominalSource> source_;
  control::Plan nominal_;  // the source's plan (simple: the whole walk; mann: regenerated)
  // the odometry's base against the true one: at every whole minute, the largest, the last
  nlohmann::json drift_per_minute_ = nlohmann::json::array();
  double max_drift_m_ = 0, max_drift_yaw_ = 0, last_drift_m_ = 0, last_drift_yaw_ = 0;
  control::Plan control_plan_;  // what the control layer follows: nominal, or adjusted by the NMPC
  std::vector<Eigen::Vector3d> adjustment_offsets_[2];  // control - nominal per step, kept across regenerations
  estimation::LeggedOdometry odometry_;
  estimation::JointVelocityEstimator kalman_;
  control::TrajectoryController control_;
  estimation::ExternalWrenchEstimator wrench_;  // after control_: it takes the model's mass from it
  std::unique_ptr<Adjustment> adjustment_;  // none without adjustment (the nominal is followed as it is)
  adjustment::StepTiming step_timing_;
  control::ContactGate contact_gate_;  // early touchdowns and held lift-offs, into control_plan_
  // The step timing's landing in control_plan_ this tick: which foot and step, the plan's step, the adapted one.
  struct AdaptedLanding {
    int foot = -1, step = -1;
    control::Footstep planned, adapted;
  };
  AdaptedLanding adapted_, last_adapted_;  // this tick's (foot -1: none), the last one written (hysteresis)
  AdaptedLanding early_[2];  // per foot: a touchdown that came before the nominal's, kept across regenerations
  int touchdowns_adapted_ = 0;
  double max_earlier_ = 0, max_moved_ = 0;  // s, m: the adapted touchdowns' largest
  control::ControlFeedback feedback_;
  const control::ControlOutput* out_ = nullptr;
  robot::Frame arm_ft_[2];
  control::FootRectangle sole_;  // the model's, for the measured ZMP
  Eigen::Vector3d external_torque_ = Eigen::Vector3d::Zero();
  int anchor_ = 0;  // the odometry's anchor foot (0 = left)
  long tick_ = 0;
  robot::JointVector posture_ = robot::JointVector::Zero();  // the nominal posture of the last step()
  io::TimingStats control_timing_;
  // measured joints vs the nominal posture (the IK postural) from the walk's start on: sums of squares, samples
  robot::JointVector postural_sq_ = robot::JointVector::Zero();
  long postural_samples_ = 0;
};

}  // namespace stylewalk::walking
