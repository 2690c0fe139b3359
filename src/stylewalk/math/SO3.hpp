#pragma once
// Small SO(3) helpers (exponential and logarithm maps, yaw).
#include <cmath>

#include <Eigen/Geometry>

namespace stylewalk::math {

inline Eigen::Matrix3d expSO3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

inline Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

inline Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

inline double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// The heading halfway between a and b (the shorter way round), e.g. the mean yaw of two feet.
inline double meanAngle(double a, double b) { return a + 0.5 * wrapAngle(b - a); }

}  // namespace stylewalk::math
