#pragma once
// The MANN run autoregressively (paper III-A "Real-time inference"; the authors' MANNAutoregressive,
// reference-implementation.md sect. 2). One step, at T_DNN of network time:
//  1. input: the past 1 s of the ground-projected base (51 samples, every 10th taken: 6 points) re-expressed
//     in the current facing-direction frame; the 6 future points blended from the network's previous
//     prediction to the user's desired trajectory with T_i = ((i+1)/6)^tau (tau 1.5 positions, 1.3 facing
//     and velocities); the previous predicted joint positions and velocities fed back;
//  2. the network's prediction;
//  3. the new base: position by kinematics of the predicted posture with the support corner (the lowest of the
//     8 foot corners) held where it was when it became the support, on the ground; yaw (base_yaw) either by
//     kinematics too, the support foot keeping its yaw (as the retargeted stance feet do: the base turns through
//     the legs' joints, so turning takes steps), or, as the authors, integrated from the predicted yaw rate (0
//     while "stopped": the input did not change), which turns the whole robot about its support corner; base
//     velocity from that corner's Jacobian (zero corner velocity);
//  4. C1's centroidal quantities by kinematics of that posture: CoM, its velocity, angular momentum.
// The whole state between steps is AutoregressiveState (fixed size, copyable): C2 restarts from a copy.
#include <array>
#include <limits>

#include <Eigen/Geometry>

#include "stylewalk/generation/Joystick.hpp"
#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/generation/MannFeatures.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::generation {

enum class BaseYaw { SupportFoot, Predicted };

struct AutoregressionParams {
  double foot_corner_x = 0.08;       // m, corners at (+-x, +-y, 0) in the sole frame (the authors' mann.ini)
  double foot_corner_y = 0.03;       // m
  double stopped_tolerance = 0.05;   // relative change of every input block below which the robot is stopped
  double position_blending = 1.5;    // tau of the future base positions
  double direction_blending = 1.3;   // tau of the future facing directions and velocities
  int inference_threads = 1;         // threads of one network inference (Mann), the generation's included
  BaseYaw base_yaw = BaseYaw::Predicted;  // generation.base_yaw: "predicted" (the authors') | "support_foot"
  static AutoregressionParams fromConfig(io::Config& c);  // keys generation.*
};

// The kinematic result of one step (world frame; per unit mass where noted).
struct MannPosture {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  robot::JointVector s = robot::JointVector::Zero(), ds = robot::JointVector::Zero();
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();
  double yaw_rate = 0;  // rad/s, the base's (integrated into its orientation)
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // about the CoM, per unit mass, m^2/s
  std::array<Eigen::Isometry3d, 2> sole{Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  std::array<double, 2> lowest_corner{0, 0};  // height of each foot's lowest corner, m
  double joint_limit_excess = 0;              // rad the prediction went beyond the joint limits (clamped)
};

struct AutoregressiveState {
  using Window = std::array<Eigen::Vector2d, kPastSamples>;
  using Future = std::array<Eigen::Vector2d, kFuturePoints>;
  Window past_position, past_facing, past_velocity;  // world, ring buffer, oldest at `head`
  int head = 0;
  Future future_position, future_facing, future_velocity;  // the last prediction, current facing frame
  Eigen::Matrix<float, kInputSize, 1> previous_input = Eigen::Matrix<float, kInputSize, 1>::Zero();
  bool stopped = true;
  Eigen::Vector2d facing = Eigen::Vector2d::UnitX();  // world
  int support_foot = -1, support_corner = -1;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  // world xy of the support corner
  double anchor_yaw = 0;                              // world yaw of the support sole (base_yaw support_foot)
  MannPosture posture;
  long steps = 0;
};

class MannAutoregression {
 public:
  // Throws io::InputError (naming `origin`) when the model's layout is not the generation's.
  MannAutoregression(MannWeights weights, const robot::MjModelPtr& model, const AutoregressionParams& p,
                     const std::string& origin = "model");
  // Standing still in posture s with the base at `base` (e.g. robot::standingBasePose).
  AutoregressiveState initialState(const robot::JointVector& s, const Eigen::Isometry3d& base);
  // One network step of T_DNN towards the desired trajectory.
  void step(AutoregressiveState& x, const DesiredTrajectory& desired);
  const robot::RobotModel& model() const { return model_; }
  // The network input of the last step (dataset units).
  const Eigen::VectorXf& lastInput() const { return input_; }
  // The styles of a style-conditioned model (empty: one style, kDefaultStyle) and the one it walks: every
  // step's style inputs are `weights` (one per style; a one-hot vector, or a blend while changing style).
  const std::vector<std::string>& styles() const { return styles_; }
  void setStyleWeights(const Eigen::VectorXf& weights);
  // The one-hot weights of style `name`; throws io::InputError listing the model's styles for another name.
  Eigen::VectorXf styleWeights(const std::string& name) const;

 private:
  void buildInput(const AutoregressiveState& x, const DesiredTrajectory& d);
  // Kinematics of x.posture (joints, orientation set): support corner, base position (and yaw: base_yaw
  // support_foot, its rate from `yaw_before`, the yaw of the step before; NaN: none), C1 quantities.
  void solveKinematics(AutoregressiveState& x, double yaw_before = std::numeric_limits<double>::quiet_NaN());
  void pushPast(AutoregressiveState& x) const;

  Mann mann_;
  robot::RobotModel model_;
  AutoregressionParams p_;
  robot::Frame chest_, root_, sole_[2];
  std::array<Eigen::Vector3d, 4> corners_;
  Eigen::VectorXf input_;
  std::vector<std::string> styles_;
  robot::Jacobian J_, A_;
};

}  // namespace stylewalk::generation
