#pragma once
// The external force (and torque) on the robot that the NMPC takes as a measured disturbance (paper III-B), per
// unit mass, world, from one of two sources: the momentum observer on the foot F/T sensors, which sees a push
// anywhere, or the arm F/T sensors (the reference implementation; blind to a push on the chest). While the
// robot stands before it walks, both learn their biases (the arm's weight, the F/T offsets) and give zero.
#include <Eigen/Geometry>

#include "stylewalk/estimation/MomentumObserver.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::estimation {

struct ExternalWrenchParams {
  enum class Source { Momentum, ArmFt } source = Source::Momentum;  // "momentum" | "arm_ft"
  double arm_filter_time = 0.05;  // s, low-pass of the arm F/T force (the arm's own inertia rings after a push)
  double observer_time = 0.05;    // s, time constant of the momentum observer
  static ExternalWrenchParams fromConfig(io::Config& c);  // keys estimation.*
};

// One tick's readings: the F/T forces in their sensor frames, and the frames and the CoM from the legged
// odometry (world).
struct WrenchReadings {
  Eigen::Vector3d foot_force[2];
  Eigen::Matrix3d sole_rotation[2];
  Eigen::Vector3d arm_force[2];
  Eigen::Isometry3d arm_frame[2];
  Eigen::Vector3d com, com_velocity;
};

class ExternalWrenchEstimator {
 public:
  // window (ticks) and tau (s): the finite difference and low-pass of the CoM velocity, which the observer's foot
  // forces share; mass: kg; dt: s.
  ExternalWrenchEstimator(const ExternalWrenchParams& p, int window, double tau, double mass, double dt);

  // learning: the robot stands still and the readings are biases (counted once `settled`, past the start).
  void step(const WrenchReadings& r, bool learning, bool settled);
  const Eigen::Vector3d& force() const { return force_; }        // the source's
  const Eigen::Vector3d& observed() const { return observed_; }  // the momentum observer's, whichever the source
  const Eigen::Vector3d& armForceWorld(int arm) const { return arm_world_[arm]; }  // raw, N
  // About the CoM: the arm forces' moments; zero with the observer, whose force is taken to act at the CoM.
  Eigen::Vector3d torque(const WrenchReadings& r) const;

 private:
  // the running mean of the standing biases with one more sample
  Eigen::Vector3d addToMean(const Eigen::Vector3d& mean, const Eigen::Vector3d& sample) const;

  ExternalWrenchParams p_;
  double mass_, dt_;
  MomentumObserver observer_;
  Eigen::Vector3d observer_bias_ = Eigen::Vector3d::Zero();  // while standing: F/T biases seen as a force
  Eigen::Vector3d arm_bias_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // world, from standing
  int bias_samples_ = 0;  // standing samples in the bias means (arm F/T, observer)
  Eigen::Vector3d arm_world_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d arm_force_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  // per unit mass, filtered
  Eigen::Vector3d observed_ = Eigen::Vector3d::Zero(), force_ = Eigen::Vector3d::Zero();
};

}  // namespace stylewalk::estimation
