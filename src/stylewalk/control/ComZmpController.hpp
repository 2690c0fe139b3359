#pragma once
// CoM-ZMP controller (paper eq. ZMP_controller, after Choi et al.):
//   pdot*_G = pdot_ref - K_zmp (x_zmp_ref - x_zmp) + K_G (p_ref - p_G),   in the ground plane.
// The gains act in the frame rotated by the robot's yaw. Also: the measured ZMP from the foot F/T sensors.
#include <Eigen/Geometry>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::control {

struct ComZmpParams {
  Eigen::Vector2d com_gain{0.5, 0.5};  // 1/s (the reference implementation: 4; docs/design/trajectory-control.md)
  Eigen::Vector2d zmp_gain{0.1, 0.1};  // 1/s (simulation value; the robot used 0.8)
  static ComZmpParams fromConfig(io::Config& c);
};

class ComZmpController {
 public:
  explicit ComZmpController(ComZmpParams p = {}) : p_(p) {}
  Eigen::Vector2d step(const Eigen::Vector2d& com_ref, const Eigen::Vector2d& com_vel_ref,
                       const Eigen::Vector2d& zmp_ref, const Eigen::Vector2d& com, const Eigen::Vector2d& zmp,
                       double yaw) const;

 private:
  ComZmpParams p_;
};

// Half sizes of the rectangle to which a foot's local ZMP is saturated: the model's sole
// (robot::RobotModel::soleHalfSize).
struct FootRectangle {
  double half_length = 0, half_width = 0;
};

// ZMP in the world ground plane from the two foot wrenches (ground reaction in each sole frame, about its
// origin) and the sole poses; each foot's local ZMP is saturated to its rectangle, and feet with less than
// `min_fz` normal force are ignored. Returns false when no foot is loaded.
bool measuredZmp(const Eigen::Vector3d force[2], const Eigen::Vector3d torque[2], const Eigen::Isometry3d sole[2],
                 const FootRectangle& rect, double min_fz, Eigen::Vector2d& zmp);

}  // namespace stylewalk::control
