#pragma once
// Foot force admittance for a position-controlled robot (the foot force difference control of Kajita et al.
// 2010's stabiliser): with stiff joints, millimetres of mismatch between the planned and the real ground decide
// how the weight is shared in double support. The feet therefore move up/down against each other to bring the
// difference of their normal forces to the one the desired ZMP implies. The offset leaks back to zero, so the
// plan is followed on average.
// Foot roll damping (the same stabiliser's ankle torque control, about the sole's x axis only):
// each foot in contact rolls with its ankle torque error, theta' = K (tau_x measured - tau_x desired) - theta /
// leak, so a sole pressed onto its outer or inner edge turns back flat instead of tipping the robot over that
// edge. The desired centre of pressure is the desired ZMP in the stance foot (single support; the foot centre in
// double support), kept within a band of the sole. Damping the pitch as well made the network's walks fall.
#include <Eigen/Geometry>

#include "stylewalk/control/SwingFootPlanner.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::control {

struct FootAdmittanceParams {
  double force_gain = 5e-4;     // m / (N s), on the normal-force difference in double support
  double leak_time = 0.5;       // s
  double max_height = 0.02;     // m
  double torque_gain = 0.0015;  // rad / (N m s), foot roll damping (0 = off)
  double tilt_leak_time = 0.5;  // s
  double max_tilt = 0.2;        // rad
  double cop_half_width = 0.03;  // m, the desired centre of pressure stays within +-this of the sole's centre line
  static FootAdmittanceParams fromConfig(io::Config& c);
};

struct FootWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();  // ground on foot, sole frame
};

class FootAdmittance {
 public:
  explicit FootAdmittance(FootAdmittanceParams p = {}) : p_(p) {}
  // feet: desired foot states (heights modified in place in double support); measured: F/T per foot;
  // zmp_ref: desired ZMP; weight: m g.
  void step(FootState feet[2], const FootWrench measured[2], const Eigen::Vector2d& zmp_ref, double weight,
            double dt);
  void reset();

 private:
  void damp(FootState& foot, const FootWrench& measured, const Eigen::Vector2d& cop_world, int k, double dt);

  FootAdmittanceParams p_;
  double height_diff_ = 0;  // z_left - z_right
  double roll_[2] = {0, 0};  // rad, per foot
};

}  // namespace stylewalk::control
