#include <gtest/gtest.h>

#include <limits>

#include "stylewalk/control/ContactGate.hpp"

namespace control = stylewalk::control;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.002;

control::Footstep step(double t_on, double t_off, double x = 0) {
  control::Footstep s;
  s.t_on = t_on, s.t_off = t_off, s.position.x() = x;
  return s;
}

// Left: contact until 1.0, swing, landing at 2.0 (x 0.3). Right: on the ground throughout.
void plan(control::ContactSequence feet[2]) {
  feet[0].steps = {step(-kInf, 1.0), step(2.0, kInf, 0.3)};
  feet[1].steps = {step(-kInf, kInf)};
}

control::FootState descending(double z, double x) {
  control::FootState f;
  f.pose.translation() = Eigen::Vector3d(x, 0.005, z);
  f.linear_velocity.z() = -0.1;
  f.in_contact = false;
  return f;
}
}  // namespace

TEST(ContactGate, ALiftOffWaitsForTheOtherFootsWeightAndThenGoes) {
  control::ContactGateParams p;
  p.min_support_force = 100;
  control::ContactGate gate(p);
  control::ContactSequence feet[2];
  plan(feet);
  double t = 1.0;
  const double unloaded[2] = {500, 20};
  for (int k = 0; k < 25; ++k, t += kDt) {  // 50 ms with the right foot unloaded
    gate.holdLiftOffs(feet, t, kDt, unloaded);
    EXPECT_EQ(feet[0].activeAt(t), 0) << t;  // the left foot stays down
  }
  const double loaded[2] = {300, 250};
  gate.holdLiftOffs(feet, t, kDt, loaded);
  EXPECT_EQ(feet[0].activeAt(t), -1);  // released: it lifts now
  EXPECT_NEAR(gate.maxDelay(), 0.05, 1e-9);
  EXPECT_EQ(gate.holds(), 1);
  // a lift-off that has begun is never undone, unloaded or not
  t += kDt;
  gate.holdLiftOffs(feet, t, kDt, unloaded);
  EXPECT_EQ(feet[0].activeAt(t), -1);
  EXPECT_EQ(feet[1].activeAt(t), 0);  // the right foot never had a lift-off to hold
}

TEST(ContactGate, AHoldEndsAtItsLongestDelayOrWhereTheSwingWouldBeTooShort) {
  for (const double max_delay : {0.1, 1.0}) {
    control::ContactGateParams p;
    p.min_support_force = 100, p.max_delay = max_delay, p.min_swing = 0.5;
    control::ContactGate gate(p);
    control::ContactSequence feet[2];
    plan(feet);
    const double unloaded[2] = {500, 0};
    for (double t = 1.0; t < 2.0; t += kDt) {  // as the control loop: the gate, then the plan is read
      gate.holdLiftOffs(feet, t, kDt, unloaded);
      if (feet[0].activeAt(t) < 0) break;
    }
    // held until 1.1 s, or until 0.5 s of swing were left before the landing at 2.0
    EXPECT_NEAR(gate.maxDelay(), std::min(max_delay, 0.5), 2 * kDt) << max_delay;
  }
}

TEST(ContactGate, OffHoldsNothingAndLandsNothing) {
  control::ContactGateParams p;
  p.touchdown_force = p.min_support_force = 0;
  control::ContactGate gate(p);
  control::ContactSequence feet[2];
  plan(feet);
  const double unloaded[2] = {500, 0};
  gate.holdLiftOffs(feet, 1.0, kDt, unloaded);
  EXPECT_EQ(feet[0].steps[0].t_off, 1.0);
  EXPECT_FALSE(gate.touchdown(descending(0.005, 0.296), 400, 1.8, 1.0, 0.0, feet[0].steps[1]));
}

TEST(ContactGate, ADescendingFootThatCarriesWeightHasLandedWhereItIs) {
  control::ContactGateParams p;
  p.touchdown_force = 100;
  control::ContactGate gate(p);
  control::ContactSequence feet[2];
  plan(feet);
  control::Footstep& land = feet[0].steps[1];
  // not yet: unloaded, before mid-swing, rising, too high above the landing, or a landing the NMPC moved
  EXPECT_FALSE(gate.touchdown(descending(0.005, 0.296), 50, 1.8, 1.0, 0.0, land));
  EXPECT_FALSE(gate.touchdown(descending(0.005, 0.296), 400, 1.4, 1.0, 0.0, land));
  control::FootState rising = descending(0.005, 0.296);
  rising.linear_velocity.z() = 0.1;
  EXPECT_FALSE(gate.touchdown(rising, 400, 1.8, 1.0, 0.0, land));
  EXPECT_FALSE(gate.touchdown(descending(0.03, 0.296), 400, 1.8, 1.0, 0.0, land));
  EXPECT_FALSE(gate.touchdown(descending(0.005, 0.296), 400, 1.8, 1.0, 0.03, land));  // a recovery step
  EXPECT_EQ(land.t_on, 2.0);
  // loaded while descending near the ground: on the ground now, at the desired foot's place
  ASSERT_TRUE(gate.touchdown(descending(0.005, 0.25), 400, 1.8, 1.0, 0.0, land));  // 5 cm short
  EXPECT_EQ(land.t_on, 1.8);
  EXPECT_DOUBLE_EQ(land.position.x(), 0.25);
  EXPECT_DOUBLE_EQ(land.position.y(), 0.005);
  EXPECT_EQ(feet[0].activeAt(1.8), 1);
  EXPECT_NEAR(gate.maxEarlier(), 0.2, 1e-12);
  EXPECT_EQ(gate.touchdowns(), 1);
}
