#include "stylewalk/control/TrajectoryController.hpp"

#include "stylewalk/math/Constants.hpp"

namespace stylewalk::control {

TrajectoryControlParams TrajectoryControlParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("control");
  TrajectoryControlParams p;
  p.swing = SwingFootParams::fromConfig(c);
  p.com_zmp = ComZmpParams::fromConfig(c);
  p.ik = IkParams::fromConfig(c);
  p.admittance = FootAdmittanceParams::fromConfig(c);
  p.measured_tilt = g.boolean("measured_tilt", p.measured_tilt);
  p.chest_tilt_from_posture = g.boolean("chest_tilt_from_posture", p.chest_tilt_from_posture);
  p.estimated_base = g.boolean("estimated_base", p.estimated_base);
  return p;
}

namespace {

// An orientation without its yaw: roll and pitch about the heading.
Eigen::Matrix3d tiltOf(const Eigen::Matrix3d& R) { return math::rotZ(-math::yawOf(R)) * R; }

}  // namespace

TrajectoryController::TrajectoryController(robot::MjModelPtr model, TrajectoryControlParams p)
    : p_(p), swing_{SwingFootPlanner(p.swing), SwingFootPlanner(p.swing)}, com_zmp_(p.com_zmp), ik_(model, p.ik),
      posture_model_(model), chest_(posture_model_.frame("chest")), admittance_(p.admittance) {}

void TrajectoryController::reset(const Eigen::Isometry3d& base, const robot::JointVector& s) {
  ik_.reset(base, s);
  admittance_.reset();
  auto& m = ik_.model();
  m.setState(base.translation(), Eigen::Quaterniond(base.linear()), s);
  out_.com_des = m.comPosition().head<2>();
  root_minus_com_z_ = base.translation().z() - m.comPosition().z();
  chest_tilt_ = tiltOf(m.framePose(chest_).linear());
  root_tilt_ = tiltOf(base.linear());
  out_.s_ref = s;
}

const ControlOutput& TrajectoryController::step(const Plan& plan, double t, const ControlFeedback& fb, double dt) {
  const CentroidalSample ref = plan.centroidal.at(t);
  for (int k = 0; k < 2; ++k) targets_.feet[k] = swing_[k].step(plan.feet[k], t);
  if (fb.feet_valid) admittance_.step(targets_.feet, fb.feet, ref.zmp, ik_.model().totalMass() * math::kGravity, dt);
  const double yaw =
      math::meanAngle(math::yawOf(targets_.feet[kLeft].pose.linear()), math::yawOf(targets_.feet[kRight].pose.linear()));

  const Eigen::Vector2d zmp = fb.zmp_valid ? fb.zmp : ref.zmp;
  out_.com_vel_des = com_zmp_.step(ref.com.head<2>(), ref.com_vel.head<2>(), ref.zmp, fb.com_xy, zmp, yaw);
  out_.com_des += dt * out_.com_vel_des;  // integrated into the IK's CoM setpoint

  targets_.com_xy = out_.com_des;
  targets_.com_vel_xy = out_.com_vel_des;
  targets_.root_z = ref.com.z() + root_minus_com_z_;
  targets_.root_z_vel = ref.com_vel.z();
  targets_.root = math::rotZ(yaw) * root_tilt_;
  targets_.angular_momentum = ik_.model().totalMass() * ref.ang_mom;
  targets_.posture = plan.postureAt(t);
  if (p_.chest_tilt_from_posture) {
    posture_model_.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond(root_tilt_), targets_.posture);
    targets_.chest = math::rotZ(yaw) * tiltOf(posture_model_.framePose(chest_).linear());
  } else {
    targets_.chest = math::rotZ(yaw) * chest_tilt_;
  }
  targets_.posture_velocity = plan.postures.velocity(t);  // zero without samples
  if (p_.estimated_base && fb.base_valid)
    ik_.setBase(fb.base);
  else if (p_.measured_tilt && fb.base_valid)
    ik_.setBaseTilt(fb.base.linear());
  out_.ik_status = ik_.step(targets_, dt);
  out_.s_ref = ik_.joints();
  out_.reference = ref;
  out_.feet[0] = targets_.feet[0];
  out_.feet[1] = targets_.feet[1];
  return out_;
}

}  // namespace stylewalk::control
