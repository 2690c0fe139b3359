#include "stylewalk/walking/Walking.hpp"

#include "stylewalk/robot/Posture.hpp"

namespace stylewalk::walking {

WalkingParams WalkingParams::fromConfig(io::Config& c) {
  WalkingParams p;
  p.planner = generation::SimplePlannerParams::fromConfig(c);
  p.control = control::TrajectoryControlParams::fromConfig(c);
  p.min_foot_force = c.number("control.min_foot_force", p.min_foot_force, 0, 500);
  return p;
}

SimpleWalking::SimpleWalking(robot::MjModelPtr model, const WalkingParams& p, double control_dt)
    : p_(p), dt_(control_dt), odometry_(model), control_(model, p.control) {
  // The robot starts in the initial posture, soles flat at z = 0 (as sim::Plant::reset puts it).
  robot::RobotModel kin(model);
  const robot::JointVector s0 = robot::initialPosture();
  const Eigen::Isometry3d base0 = robot::standingBasePose(kin, s0);
  kin.setState(base0.translation(), Eigen::Quaterniond(base0.linear()), s0);
  const Eigen::Isometry3d soles[2] = {kin.framePose(kin.frame("l_sole")), kin.framePose(kin.frame("r_sole"))};
  plan_ = generation::planSimpleWalk(p.planner, soles, kin.comPosition(), base0.translation(), s0);
  control_.reset(base0, s0);
}

int SimpleWalking::anchorFoot(double t) const {
  // the foot on the ground; in double support the one that has been there longer
  const auto& feet = plan_.plan.feet;
  const int a[2] = {feet[0].activeAt(t), feet[1].activeAt(t)};
  if (a[0] >= 0 && a[1] >= 0) return feet[0].steps[a[0]].t_on <= feet[1].steps[a[1]].t_on ? 0 : 1;
  return a[0] >= 0 ? 0 : 1;
}

void SimpleWalking::step(const sim::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) {
  const double t = sensors.t;
  const int anchor = anchorFoot(t);
  const auto& seq = plan_.plan.feet[anchor];
  const int idx = std::max(seq.activeAt(t), 0);
  odometry_.update(sensors.s, anchor, seq.steps[idx].pose(), sensors.imu_orientation.toRotationMatrix());
  const Eigen::Vector3d force[2] = {sensors.l_foot.force, sensors.r_foot.force};
  const Eigen::Vector3d torque[2] = {sensors.l_foot.torque, sensors.r_foot.torque};
  const Eigen::Isometry3d soles[2] = {odometry_.sole(0), odometry_.sole(1)};
  feedback_.zmp_valid = control::measuredZmp(force, torque, soles, {}, p_.min_foot_force, feedback_.zmp);
  feedback_.com_xy = odometry_.com().head<2>();
  feedback_.feet[0] = {sensors.l_foot.force, sensors.l_foot.torque};
  feedback_.feet[1] = {sensors.r_foot.force, sensors.r_foot.torque};
  feedback_.feet_valid = true;
  feedback_.base_orientation = odometry_.base().linear();
  feedback_.base_orientation_valid = true;
  out_ = &control_.step(plan_.plan, t, feedback_, dt_);
  s_ref = out_->s_ref;
  ds_ref = control_.ik().velocity().tail<robot::kJoints>();
}

std::vector<std::string> SimpleWalking::logColumns() const {
  return {"com_ref_x", "com_ref_y", "com_ref_z", "com_des_x", "com_des_y", "com_meas_x", "com_meas_y",
          "zmp_ref_x", "zmp_ref_y", "zmp_meas_x", "zmp_meas_y", "l_foot_des_x", "l_foot_des_y", "l_foot_des_z",
          "r_foot_des_x", "r_foot_des_y", "r_foot_des_z", "ik_status"};
}

void SimpleWalking::logValues(double* v) const {
  if (!out_) return;
  const auto& r = out_->reference;
  const double values[] = {r.com.x(), r.com.y(), r.com.z(), out_->com_des.x(), out_->com_des.y(),
                           feedback_.com_xy.x(), feedback_.com_xy.y(), r.zmp.x(), r.zmp.y(),
                           feedback_.zmp_valid ? feedback_.zmp.x() : r.zmp.x(),
                           feedback_.zmp_valid ? feedback_.zmp.y() : r.zmp.y(),
                           out_->feet[0].pose.translation().x(), out_->feet[0].pose.translation().y(),
                           out_->feet[0].pose.translation().z(), out_->feet[1].pose.translation().x(),
                           out_->feet[1].pose.translation().y(), out_->feet[1].pose.translation().z(),
                           static_cast<double>(out_->ik_status)};
  std::copy(std::begin(values), std::end(values), v);
}

void SimpleWalking::addSummary(nlohmann::json& s, const sim::TrueState& end) const {
  s["planner"] = "simple";
  s["steps"] = plan_.swings;
  s["plan_end_time_s"] = plan_.end_time;
  s["plan_final_base_xy"] = {plan_.final_base_xy.x(), plan_.final_base_xy.y()};
  s["final_base_error_m"] = (end.base_pos.head<2>() - plan_.final_base_xy).norm();
  s["ik_failures"] = control_.ik().failures();
  s["ik_fallbacks"] = control_.ik().fallbacks();
  s["swing_replans"] = control_.swingReplans();
}

}  // namespace stylewalk::walking
