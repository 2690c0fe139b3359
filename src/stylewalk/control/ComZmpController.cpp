#include "stylewalk/control/ComZmpController.hpp"

#include <algorithm>

#include "stylewalk/math/SO3.hpp"

namespace stylewalk::control {

ComZmpParams ComZmpParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("control.com_zmp");
  ComZmpParams p;
  for (int i = 0; i < 2; ++i) {
    const std::string axis = i == 0 ? "x" : "y";
    p.com_gain[i] = g.number("com_gain_" + axis, p.com_gain[i], 0, 100);
    p.zmp_gain[i] = g.number("zmp_gain_" + axis, p.zmp_gain[i], 0, 100);
  }
  return p;
}

Eigen::Vector2d ComZmpController::step(const Eigen::Vector2d& com_ref, const Eigen::Vector2d& com_vel_ref,
                                       const Eigen::Vector2d& zmp_ref, const Eigen::Vector2d& com,
                                       const Eigen::Vector2d& zmp, double yaw) const {
  const Eigen::Matrix2d R = math::rotZ(yaw).topLeftCorner<2, 2>();
  const Eigen::Matrix2d Kz = R * p_.zmp_gain.asDiagonal() * R.transpose();
  const Eigen::Matrix2d Kc = R * p_.com_gain.asDiagonal() * R.transpose();
  return com_vel_ref - Kz * (zmp_ref - zmp) + Kc * (com_ref - com);  // eq. (ZMP_controller)
}

bool measuredZmp(const Eigen::Vector3d force[2], const Eigen::Vector3d torque[2], const Eigen::Isometry3d sole[2],
                 const FootRectangle& rect, double min_fz, Eigen::Vector2d& zmp) {
  double total = 0;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k = 0; k < 2; ++k) {
    const double fz = force[k].z();
    if (fz < min_fz) continue;
    const Eigen::Vector3d local(std::clamp(-torque[k].y() / fz, -rect.half_length, rect.half_length),
                                std::clamp(torque[k].x() / fz, -rect.half_width, rect.half_width), 0.0);
    sum += fz * (sole[k] * local).head<2>();
    total += fz;
  }
  if (total <= 0) return false;
  zmp = sum / total;
  return true;
}

}  // namespace stylewalk::control
