#include "stylewalk/control/SwingFootPlanner.hpp"

#include <algorithm>

namespace stylewalk::control {

SwingFootParams SwingFootParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("control.swing_foot");
  SwingFootParams p;
  p.step_height = g.number("step_height", p.step_height, 0.0, 0.3);
  p.apex_fraction = g.number("apex_fraction", p.apex_fraction, 0.1, 0.9);
  const std::string order = g.string("interpolation", "min_acceleration");
  if (order == "min_jerk") {
    p.order = math::SplineOrder::MinJerk;
  } else if (order != "min_acceleration") {
    throw io::InputError("config " + c.origin() + ": key 'control.swing_foot.interpolation': expected "
                         "\"min_acceleration\" or \"min_jerk\", got \"" + order + "\"");
  }
  return p;
}

void SwingFootPlanner::plan(const Footstep& lift, const Footstep& land, double t) {
  // Start from the current desired state when replanning mid-swing, from the lift-off contact otherwise.
  const bool fresh = !planned_;
  const Eigen::Vector3d p0 = fresh ? lift.position : Eigen::Vector3d(state_.pose.translation());
  const Eigen::Vector3d v0 = fresh ? Eigen::Vector3d::Zero() : state_.linear_velocity;
  const Eigen::Vector3d a0 = fresh ? Eigen::Vector3d::Zero() : state_.linear_acceleration;
  const double t0 = fresh ? lift.t_off : t, t1 = std::max(land.t_on, t0 + 1e-3);
  for (int k = 0; k < 2; ++k) {
    const double times[2] = {t0, t1}, pos[2] = {p0[k], land.position[k]};
    axis_[k].build(p_.order, times, pos, 2, {v0[k], a0[k]}, {0, 0});
  }
  // Past the apex a later landing (a postponed touchdown) must not lift the foot again: it keeps descending.
  const bool descending = !fresh && t >= t_apex_;
  const double t_apex = descending ? t0 : lift.t_off + p_.apex_fraction * (land.t_on - lift.t_off);
  t_apex_ = t_apex;
  const double z_apex = std::max(lift.position.z(), land.position.z()) + p_.step_height;
  if (t_apex > t0 + 1e-3 && t_apex < t1 - 1e-3) {
    const double times[3] = {t0, t_apex, t1}, pos[3] = {p0.z(), z_apex, land.position.z()};
    axis_[2].build(p_.order, times, pos, 3, {v0.z(), a0.z()}, {0, 0});
  } else {
    const double times[2] = {t0, t1}, pos[2] = {p0.z(), land.position.z()};
    axis_[2].build(p_.order, times, pos, 2, {v0.z(), a0.z()}, {0, 0});
  }
  // Orientation: geodesic from the current orientation, with the current angular speed along it.
  R0_ = fresh ? lift.pose().linear() : state_.pose.linear();
  phi_ = math::logSO3(R0_.transpose() * land.pose().linear());
  const double phi2 = phi_.squaredNorm();
  const double s_dot0 = fresh || phi2 < 1e-12 ? 0.0 : (R0_.transpose() * state_.angular_velocity).dot(phi_) / phi2;
  const double times[2] = {t0, t1}, s[2] = {0.0, 1.0};
  angle_.build(p_.order, times, s, 2, {s_dot0, 0}, {0, 0});
  target_ = land;
  planned_ = true;
}

const FootState& SwingFootPlanner::step(const ContactSequence& contacts, double t) {
  const int active = contacts.activeAt(t);
  if (active >= 0) {
    const Footstep& f = contacts.steps[active];
    state_.pose = f.pose();
    state_.linear_velocity.setZero();
    state_.angular_velocity.setZero();
    state_.linear_acceleration.setZero();
    state_.in_contact = true;
    planned_ = false;
    return state_;
  }
  const int next = contacts.nextAfter(t);
  if (next <= 0) return state_;  // no landing planned: hold the last desired state
  const Footstep& lift = contacts.steps[next - 1];
  const Footstep& land = contacts.steps[next];
  if (!planned_) {
    plan(lift, land, t);
  } else if ((land.position - target_.position).norm() > 1e-6 || std::abs(land.yaw - target_.yaw) > 1e-6 ||
             std::abs(land.t_on - target_.t_on) > 1e-6) {
    plan(lift, land, t);
    ++replans_;
  }
  for (int k = 0; k < 3; ++k) {
    const math::SplineSample s = axis_[k].evaluate(t);
    state_.pose.translation()[k] = s.position;
    state_.linear_velocity[k] = s.velocity;
    state_.linear_acceleration[k] = s.acceleration;
  }
  const math::SplineSample a = angle_.evaluate(t);
  state_.pose.linear() = R0_ * math::expSO3(a.position * phi_);
  state_.angular_velocity = R0_ * (a.velocity * phi_);
  state_.in_contact = false;
  return state_;
}

}  // namespace stylewalk::control
