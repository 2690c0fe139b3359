#pragma once
// The ground-plane feature conventions of the MANN's input and output (reference-implementation.md sect. 2),
// shared by the autoregression and the dataset features (mocap/Features.cpp computes the same quantities on
// mocap frames; these are the functions both can call):
//  * the facing-direction frame sits at the ground-projected base; its x axis is the normalised sum of the
//    chest and root x axes projected on the ground;
//  * 12 points at t + 0.2 s * i, i = -5 .. 6 (every 10th frame at 50 Hz): six past and present, six future;
//  * input  (124) = positions | facing directions | velocities of the 12 points (x, y interleaved), in the
//                   facing frame of t | s_t (26) | ds_t (26); a style-conditioned model has one more per style;
//  * output  (91) = the 6 future points of t+1 (positions | facing | velocities, frame of t+1) | s_{t+1} |
//                   ds_{t+1} | base velocity at t+1 (vx, vy in its facing frame, yaw rate).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::generation {

inline constexpr double kNetworkPeriod = 0.02;  // s, T_DNN (50 Hz features)
inline constexpr int kPoints = 12, kPastPoints = 6, kFuturePoints = kPoints - kPastPoints;
inline constexpr int kPointStep = 10;                                  // frames between two points
inline constexpr int kPastSamples = (kPastPoints - 1) * kPointStep + 1;  // 51: the past 1 s and the present
inline constexpr int kInputSize = 6 * kPoints + 2 * robot::kJoints;                    // 124
inline constexpr int kOutputSize = 3 * 2 * kFuturePoints + 2 * robot::kJoints + 3;     // 91
// Offsets of the blocks in the input and output vectors.
inline constexpr int kInFacing = 2 * kPoints, kInVelocity = 4 * kPoints, kInJoints = 6 * kPoints;
inline constexpr int kOutFacing = 2 * kFuturePoints, kOutVelocity = 4 * kFuturePoints, kOutJoints = 6 * kFuturePoints;
inline constexpr int kOutBaseVelocity = kOutJoints + 2 * robot::kJoints;

// Unit facing direction (world, ground plane) from the chest and root orientations.
inline Eigen::Vector2d facingDirection(const Eigen::Matrix3d& chest, const Eigen::Matrix3d& root) {
  return (chest.col(0).head<2>() + root.col(0).head<2>()).normalized();
}

// Rotation of world ground vectors into the frame whose x axis is the unit direction d.
inline Eigen::Matrix2d toFacingFrame(const Eigen::Vector2d& d) {
  Eigen::Matrix2d R;
  R << d.x(), d.y(), -d.y(), d.x();
  return R;
}

// Checks that a model was trained on this layout: the sizes, and the feature names the dataset writes
// (mocap/Features.cpp, carried by the model file) at the start of every block. Throws io::InputError
// naming `origin`. Models without names (tests) pass on the sizes.
struct MannWeights;
void checkMannLayout(const MannWeights& w, const std::string& origin);

// A style-conditioned model's styles: the names of its inputs style_<name> after the 124 (one 1, the rest 0:
// the style it walks). Empty: a model of one style.
inline constexpr const char* kStyleInput = "style_";
std::vector<std::string> mannStyles(const MannWeights& w);
inline constexpr const char* kDefaultStyle = "normal";  // what a model without style inputs walks

}  // namespace stylewalk::generation
