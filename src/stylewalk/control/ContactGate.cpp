#include "stylewalk/control/ContactGate.hpp"

#include <algorithm>
#include <cmath>

namespace stylewalk::control {

ContactGateParams ContactGateParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("control.contact_gate");
  ContactGateParams p;
  p.touchdown_force = g.number("touchdown_force", p.touchdown_force, 0, 2000);
  p.touchdown_height = g.number("touchdown_height", p.touchdown_height, 0, 0.1);
  p.touchdown_distance = g.number("touchdown_distance", p.touchdown_distance, 0, 1);
  p.min_support_force = g.number("min_support_force", p.min_support_force, 0, 2000);
  p.max_delay = g.number("max_delay", p.max_delay, 0, 2);
  p.min_swing = g.number("min_swing", p.min_swing, 0.05, 2);
  return p;
}

bool ContactGate::touchdown(const FootState& foot, double fz, double t, double lift_off, double adjusted,
                            Footstep& land) {
  if (p_.touchdown_force <= 0 || fz < p_.touchdown_force || land.t_on <= t || adjusted > p_.touchdown_distance)
    return false;
  const bool descending = 2 * t >= lift_off + land.t_on && foot.linear_velocity.z() < 0 &&
                          foot.pose.translation().z() - land.position.z() <= p_.touchdown_height;
  if (!descending) return false;
  max_earlier_ = std::max(max_earlier_, land.t_on - t);
  ++touchdowns_;
  land.t_on = t;
  land.position.head<2>() = foot.pose.translation().head<2>();
  land.yaw = math::yawOf(foot.pose.linear());
  return true;
}

void ContactGate::holdLiftOffs(ContactSequence feet[2], double t, double dt, const double fz[2]) {
  if (p_.min_support_force <= 0) return;
  for (int f = 0; f < 2; ++f) {
    Held& held = held_[f];
    const int i = feet[f].lastStartedBy(t);
    // no lift-off ahead, or not due yet (or the plan moved it later)
    if (i < 0 || i + 1 >= static_cast<int>(feet[f].steps.size()) || !(feet[f].steps[i].t_off <= t + dt)) {
      held.step = -1;
      continue;
    }
    Footstep& stance = feet[f].steps[i];
    const bool holding = held.step == i;
    if (!holding && stance.t_off <= t - 0.5 * dt) continue;  // already lifted: never undone
    if (!holding) held = {i, stance.t_off};
    const bool unsupported = feet[1 - f].activeAt(t) >= 0 && fz[1 - f] < p_.min_support_force;
    const bool room = feet[f].steps[i + 1].t_on - (t + dt) >= p_.min_swing;
    if (unsupported && room && t + dt - held.t_off <= p_.max_delay) {
      if (!holding) ++holds_;
      stance.t_off = t + dt;
      max_delay_ = std::max(max_delay_, stance.t_off - held.t_off);
    } else {
      held.step = -1;  // released: it lifts now
    }
  }
}

}  // namespace stylewalk::control
