#include "stylewalk/control/FootAdmittance.hpp"

#include <algorithm>


namespace stylewalk::control {

FootAdmittanceParams FootAdmittanceParams::fromConfig(io::Config& c) {
  FootAdmittanceParams p;
  io::ConfigGroup g = c.group("control.foot_admittance");
  p.force_gain = g.number("force_gain", p.force_gain, 0, 0.01);
  p.leak_time = g.number("leak_time", p.leak_time, 0.01, 100);
  p.max_height = g.number("max_height", p.max_height, 0, 0.1);
  p.torque_gain = g.number("torque_gain", p.torque_gain, 0, 0.1);
  p.tilt_leak_time = g.number("tilt_leak_time", p.tilt_leak_time, 0.01, 100);
  p.max_tilt = g.number("max_tilt", p.max_tilt, 0, 0.5);
  p.cop_half_width = g.number("cop_half_width", p.cop_half_width, 0, 0.1);
  return p;
}

void FootAdmittance::reset() {
  height_diff_ = 0;
  roll_[0] = roll_[1] = 0;
}

void FootAdmittance::damp(FootState& foot, const FootWrench& measured, const Eigen::Vector2d& cop_world, int k,
                          double dt) {
  double rate = -roll_[k] / p_.tilt_leak_time;
  const double fz = measured.force.z();
  if (foot.in_contact && fz > 20.0) {
    const Eigen::Vector3d local =
        foot.pose.inverse() * Eigen::Vector3d(cop_world.x(), cop_world.y(), foot.pose.translation().z());
    const double cop_y = std::clamp(local.y(), -p_.cop_half_width, p_.cop_half_width);
    rate += p_.torque_gain * (measured.torque.x() - fz * cop_y);  // about the sole's x axis
  }
  roll_[k] = std::clamp(roll_[k] + dt * rate, -p_.max_tilt, p_.max_tilt);
  if (foot.in_contact) foot.pose.linear() = foot.pose.linear() * Eigen::AngleAxisd(roll_[k], Eigen::Vector3d::UnitX());
}

void FootAdmittance::step(FootState feet[2], const FootWrench measured[2], const Eigen::Vector2d& zmp_ref,
                          double weight, double dt) {
  const bool double_support = feet[0].in_contact && feet[1].in_contact;
  double rate = -height_diff_ / p_.leak_time;
  if (double_support) {
    // desired normal-force share of the left foot: the desired ZMP projected on the segment between the feet
    const Eigen::Vector2d l = feet[0].pose.translation().head<2>(), r = feet[1].pose.translation().head<2>();
    const Eigen::Vector2d d = l - r;
    const double share_left = std::clamp((zmp_ref - r).dot(d) / std::max(d.squaredNorm(), 1e-9), 0.0, 1.0);
    const double diff_meas = measured[0].force.z() - measured[1].force.z();
    const double diff_des = weight * (2 * share_left - 1);
    rate += p_.force_gain * (diff_meas - diff_des);  // the foot pushing too much moves up
  }
  height_diff_ = std::clamp(height_diff_ + dt * rate, -p_.max_height, p_.max_height);
  for (int k = 0; k < 2; ++k)
    if (feet[k].in_contact) feet[k].pose.translation().z() += (k == 0 ? 0.5 : -0.5) * height_diff_;
  if (p_.torque_gain <= 0) return;
  for (int k = 0; k < 2; ++k)  // single support: the desired ZMP in the stance foot; double: each foot's centre
    damp(feet[k], measured[k], double_support ? Eigen::Vector2d(feet[k].pose.translation().head<2>()) : zmp_ref, k, dt);
}

}  // namespace stylewalk::control
