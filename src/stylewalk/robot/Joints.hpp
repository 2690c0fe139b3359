#pragma once
// The 26 controlled joints in the paper's (and the network's) order.
#include <array>
#include <string_view>

#include <Eigen/Core>

namespace stylewalk::robot {

inline constexpr int kJoints = 26;
inline constexpr int kDofs = 6 + kJoints;  // floating base + joints
using JointVector = Eigen::Matrix<double, kJoints, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

inline constexpr std::array<std::string_view, kJoints> kJointNames = {
    "l_hip_pitch",      "l_hip_roll",      "l_hip_yaw",      "l_knee",   "l_ankle_pitch",    "l_ankle_roll",
    "r_hip_pitch",      "r_hip_roll",      "r_hip_yaw",      "r_knee",   "r_ankle_pitch",    "r_ankle_roll",
    "torso_pitch",      "torso_roll",      "torso_yaw",      "neck_pitch", "neck_roll",      "neck_yaw",
    "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",  "r_shoulder_pitch", "r_shoulder_roll",
    "r_shoulder_yaw",   "r_elbow"};

}  // namespace stylewalk::robot
