#pragma once
// MANN features (reference-implementation.md sect. 2-3; ADHERENT): at 50 Hz (T_DNN = 20 ms), for frame t,
//  input  (124) = 12 base points (x, y interleaved) | 12 facing directions | 12 base velocities, all on the
//                 ground in the facing-direction frame of t | s_t (26) | ds_t (26)
//  output  (91) = the 6 future points of frame t+1 (positions | facing directions | velocities, in the frame
//                 of t+1) | s_{t+1} | ds_{t+1} | base velocity at t+1 (vx, vy in its frame, yaw rate)
// The 12 points are at t + 0.2 s * i, i = -5 .. 6: six past and present (MANNAutoregressive keeps the past 1 s
// as 51 samples and takes every 10th) and six future. The facing-direction frame sits at the ground-projected
// base; its x axis is the normalised sum of the chest and root x axes projected on the ground.
#include <string>
#include <vector>

#include "stylewalk/io/Dataset.hpp"
#include "stylewalk/mocap/Motion.hpp"

namespace stylewalk::mocap {

inline constexpr double kFeatureRate = 50.0;  // Hz
inline constexpr int kPoints = 12, kPastPoints = 6, kPointStep = 10;  // frames at 50 Hz between points
inline constexpr int kInputSize = 6 * kPoints + 2 * robot::kJoints;                       // 124
inline constexpr int kOutputSize = 3 * (kPoints - kPastPoints) * 2 + 2 * robot::kJoints + 3;  // 91

std::vector<std::string> inputNames();
inline constexpr const char* kStyleInputPrefix = "style_";  // a style-conditioned dataset's extra inputs
std::vector<std::string> outputNames();

// Ground-plane quantities per frame of a motion sampled at kFeatureRate.
struct GroundTrajectory {
  std::vector<Eigen::Vector2d> position, facing, velocity;  // world, m, unit, m/s
  std::vector<double> yaw_rate;                             // rad/s of the facing direction
  std::vector<robot::JointVector> ds;                       // joint velocities, rad/s
};
GroundTrajectory groundTrajectory(robot::RobotModel& model, const RobotMotion& m);

// Samples of a motion at kFeatureRate (none when it is shorter than the window: 2.24 s).
void appendFeatures(robot::RobotModel& model, const RobotMotion& m, io::FeatureMatrix& X, io::FeatureMatrix& Y);
int featureSamples(int frames);

}  // namespace stylewalk::mocap
