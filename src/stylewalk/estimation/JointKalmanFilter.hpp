#pragma once
// Joint velocity estimation (paper III-D "Joint Velocity estimation"): one Kalman filter per joint on the
// constant-acceleration model, state [s, ds, dds], fed by the encoder positions. Fixed-size Eigen, no
// allocation per step.
#include <array>
#include <filesystem>
#include <string>

#include <Eigen/Core>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::estimation {

// ξ = (λ, Q11, Q22, Q33, R) of one joint (paper: P0 = λ I3, v ~ N(0, diag Q), w ~ N(0, R)). These defaults are
// placeholders of the order of the default encoder noise; the tuned values are JointKalmanParams::fromConfig's
// (the shipped config/kalman.toml).
struct KalmanParams {
  double lambda = 1e-4;  // rad², rad²/s², rad²/s⁴: initial state covariance P0 = λ I3
  double q_pos = 1e-10;  // rad², process noise variance of s per step
  double q_vel = 1e-6;   // rad²/s², of ds
  double q_acc = 1e-1;   // rad²/s⁴, of dds
  double r = 1e-7;       // rad², measurement noise variance
  void validate() const;  // throws io::InputError unless λ, R > 0 and Q ≥ 0
  static constexpr int kSize = 5;
  Eigen::Matrix<double, kSize, 1> asVector() const;
  static KalmanParams fromVector(const Eigen::Matrix<double, kSize, 1>& xi);
};

// One ξ per joint, in three layers: [estimation.kalman] (λ, q_pos, q_vel, q_acc, r) for every joint, then the
// per-joint tables of the tuning file `estimation.kalman.tuning` (default: the shipped GA tuning,
// config/kalman.toml, written by `stylewalk tune-kf`; "" = none), then the config's own
// [estimation.kalman.joints.<name>] tables. With the shipped file every joint is tuned, so [estimation.kalman]
// matters only with tuning = "".
struct JointKalmanParams {
  std::array<KalmanParams, robot::kJoints> joints;
  std::filesystem::path tuning;  // the tuning file applied (empty: none)
  // the GA convergence history of that tuning (tune-kf's history.csv; empty: none known), for reports only
  std::filesystem::path tuning_history;
  // Throws io::InputError naming the key or file (missing tuning file, bad value, unknown key in it).
  static JointKalmanParams fromConfig(io::Config& c);
  static std::filesystem::path shippedTuningPath();  // <source root>/config/kalman.toml
  static std::filesystem::path shippedHistoryPath();  // <source root>/config/kalman_history.csv (its GA history)
  // The [estimation.kalman] tables (defaults + one table per joint) that fromConfig reads back.
  std::string toToml() const;
};

class JointKalmanFilter {
 public:
  using Vector3 = Eigen::Vector3d;
  using Matrix3 = Eigen::Matrix3d;
  JointKalmanFilter() : JointKalmanFilter(KalmanParams{}, 0.001) {}
  JointKalmanFilter(const KalmanParams& p, double dt);

  // Prior x = (s0, 0, 0), P = λ I3.
  void reset(double s0);
  // One period: predict with the model, correct with the encoder reading y.
  void update(double y);

  double position() const { return x_[0]; }
  double velocity() const { return x_[1]; }
  double acceleration() const { return x_[2]; }
  const Vector3& state() const { return x_; }
  const Matrix3& covariance() const { return P_; }
  const Vector3& gain() const { return K_; }
  // The model is time invariant, so P reaches the Riccati fixed point; once the gain stops changing (relative
  // 1e-11) the covariance update is skipped (same estimates, 3x cheaper: the GA runs the filter ~10^9 times).
  bool steadyState() const { return steady_; }

 private:
  KalmanParams p_;
  Matrix3 F_, Q_, P_;
  Vector3 x_, K_;
  bool steady_ = false;
};

// The 26 joints' filters side by side (the controller's use):
//   JointVelocityEstimator kf(JointKalmanParams::fromConfig(config), 0.001);  // the shipped tuning + overrides
//   kf.reset(encoders);                       // once, at the first reading
//   kf.update(encoders);                      // every encoder reading, at the rate it was tuned at (1 kHz: in the
//                                             // simulation each Plant::jointSamples() entry, two per control tick)
//   kf.velocity();                            // the 26 joint velocity estimates, rad/s
class JointVelocityEstimator {
 public:
  JointVelocityEstimator(const JointKalmanParams& p, double dt);
  void reset(const robot::JointVector& s0);
  void update(const robot::JointVector& encoders);
  const robot::JointVector& velocity() const { return ds_; }

 private:
  std::array<JointKalmanFilter, robot::kJoints> filters_;
  robot::JointVector ds_ = robot::JointVector::Zero();
};

}  // namespace stylewalk::estimation
