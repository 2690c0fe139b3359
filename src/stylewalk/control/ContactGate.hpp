#pragma once
// Contact events from the feet's F/T sensors instead of the plan's clock. An open-loop plan (the network's) lifts
// and lands each foot at its own times; on the robot a foot can land early (the stance foot rolled, the ground
// came sooner) or the other foot late. Two rules (early touchdowns off by default: docs/results.md, "Endurance"):
// * early touchdown: a swinging foot past its apex that reads `touchdown_force` is on the ground now, where it
//   is. Without it the plan keeps moving a loaded foot towards its planned landing, and it slides.
// * lift-off hold: a foot leaves the ground only once the other foot, on the ground by the plan, reads
//   `min_support_force`; held tick by tick for at most `max_delay`, never leaving less than `min_swing` to the
//   touchdown. Without it a late touchdown of the other foot becomes a flight phase. A lift-off that has begun is
//   never undone.
#include "stylewalk/control/Plan.hpp"
#include "stylewalk/control/SwingFootPlanner.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::control {

struct ContactGateParams {
  double touchdown_force = 0;     // N, a descending swing foot reading this has landed (0 = off)
  double touchdown_height = 0.015;  // m, the desired foot at most this above its landing (past the apex)
  // m: a landing the NMPC moved further than this from the nominal one (a recovery step) is reached, not cut
  // short: an early touchdown there froze the step short of it and the scripted walk fell under a 68 N push
  double touchdown_distance = 0.025;
  double min_support_force = 100;  // N, the other foot's normal force before a foot lifts (0 = off)
  double max_delay = 0.2;         // s, the longest a lift-off is held
  double min_swing = 0.3;         // s, the shortest swing a held lift-off leaves before the touchdown
  bool enabled() const { return touchdown_force > 0 || min_support_force > 0; }  // either rule
  static ContactGateParams fromConfig(io::Config& c);  // keys control.contact_gate.*
};

class ContactGate {
 public:
  explicit ContactGate(ContactGateParams p = {}) : p_(p) {}
  // The swinging foot's landing `land` (the plan's next step) has come early: past the middle of the swing from
  // `lift_off`, the foot's desired state `foot` is descending within touchdown_height of it, the foot reads `fz`
  // (N), and the NMPC moved the landing by `adjusted` (m) at most touchdown_distance. Then `land` becomes the
  // touchdown at t where the desired foot is, and it returns true.
  bool touchdown(const FootState& foot, double fz, double t, double lift_off, double adjusted, Footstep& land);
  // feet: the plan's contact sequences (a held step's t_off moves to t + dt); fz: each foot's measured normal
  // force (N). Call every tick, after any change of the plan.
  void holdLiftOffs(ContactSequence feet[2], double t, double dt, const double fz[2]);
  int touchdowns() const { return touchdowns_; }   // early touchdowns
  double maxEarlier() const { return max_earlier_; }  // s, the earliest against the plan
  int holds() const { return holds_; }              // lift-offs held at least one tick
  double maxDelay() const { return max_delay_; }    // s, the longest hold

 private:
  ContactGateParams p_;
  struct Held {
    int step = -1;     // the step whose lift-off is held (-1: none)
    double t_off = 0;  // its lift-off before the hold
  } held_[2];
  int touchdowns_ = 0, holds_ = 0;
  double max_earlier_ = 0, max_delay_ = 0;
};

}  // namespace stylewalk::control
