#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "stylewalk/control/SwingFootPlanner.hpp"

namespace control = stylewalk::control;

namespace {
control::ContactSequence oneStep(double land_x, double land_yaw) {
  control::ContactSequence c;
  control::Footstep a, b;
  a.position = {0, 0.1, 0};
  a.t_on = -1, a.t_off = 1.0;
  b.position = {land_x, 0.1, 0};
  b.yaw = land_yaw;
  b.t_on = 1.6, b.t_off = std::numeric_limits<double>::infinity();
  c.steps = {a, b};
  return c;
}
}  // namespace

TEST(SwingFootPlanner, LiftsToTheApexAndLandsWithZeroVelocity) {
  for (auto order : {stylewalk::math::SplineOrder::MinAcceleration, stylewalk::math::SplineOrder::MinJerk}) {
    control::SwingFootParams p;
    p.order = order;
    control::SwingFootPlanner planner(p);
    const auto seq = oneStep(0.3, 0.2);
    double max_z = 0;
    for (double t = 0.9; t < 1.6 - 1e-9; t += 0.002) {
      const auto& s = planner.step(seq, t);
      max_z = std::max(max_z, s.pose.translation().z());
      EXPECT_EQ(s.in_contact, t < 1.0);
    }
    EXPECT_NEAR(max_z, p.step_height, 0.01);
    const auto& before = planner.step(seq, 1.6 - 1e-6);
    EXPECT_LT(before.linear_velocity.norm(), 1e-3);
    EXPECT_LT(before.angular_velocity.norm(), 1e-3);
    EXPECT_LT((before.pose.translation() - Eigen::Vector3d(0.3, 0.1, 0)).norm(), 1e-6);
    const auto& landed = planner.step(seq, 1.6);
    EXPECT_TRUE(landed.in_contact);
    EXPECT_NEAR(std::atan2(landed.pose.linear()(1, 0), landed.pose.linear()(0, 0)), 0.2, 1e-9);
  }
}

TEST(SwingFootPlanner, MidSwingReplanKeepsPositionAndVelocityContinuous) {
  control::SwingFootPlanner planner;
  auto seq = oneStep(0.3, 0.0);
  const double dt = 0.002;
  Eigen::Vector3d p_prev, v_prev;
  for (double t = 1.0 + dt; t < 1.3; t += dt) {
    const auto& s = planner.step(seq, t);
    p_prev = s.pose.translation(), v_prev = s.linear_velocity;
  }
  seq.steps[1].position = {0.35, 0.16, 0};  // the landing moves outward mid-swing (step adjustment)
  const auto& s = planner.step(seq, 1.3 + 1e-9);
  EXPECT_EQ(planner.replans(), 1);
  EXPECT_LT((s.pose.translation() - p_prev).norm(), v_prev.norm() * dt + 1e-3 * dt + 1e-9);
  EXPECT_LT((s.linear_velocity - v_prev).norm(), 0.05);  // one tick of acceleration at most
  const auto& end = planner.step(seq, 1.6 - 1e-6);
  EXPECT_LT((end.pose.translation() - Eigen::Vector3d(0.35, 0.16, 0)).norm(), 1e-5);
  EXPECT_LT(end.linear_velocity.norm(), 1e-3);
}

// The network re-times a slow last step: a touchdown postponed after the apex must not lift the foot again
// (a foot that already touched the ground would be pulled off it).
TEST(SwingFootPlanner, APostponedLandingAfterTheApexOnlyDescends) {
  control::SwingFootPlanner planner;
  auto seq = oneStep(0.3, 0.0);
  double z = 0;
  for (double t = 1.0; t < 1.45; t += 0.002) z = planner.step(seq, t).pose.translation().z();  // apex at 1.3
  seq.steps[1].t_on = 2.4;  // the landing comes 0.8 s later
  double z_max = 0;
  for (double t = 1.45; t < 2.4 - 1e-9; t += 0.002) z_max = std::max(z_max, planner.step(seq, t).pose.translation().z());
  EXPECT_LE(z_max, z + 1e-6);
  EXPECT_LT(planner.step(seq, 2.4 - 1e-6).pose.translation().z(), 1e-5);
  // before the apex a postponed landing still lifts to the full height
  control::SwingFootPlanner early;
  auto seq2 = oneStep(0.3, 0.0);
  for (double t = 1.0; t < 1.1; t += 0.002) early.step(seq2, t);
  seq2.steps[1].t_on = 2.4;
  z_max = 0;
  for (double t = 1.1; t < 2.4; t += 0.002) z_max = std::max(z_max, early.step(seq2, t).pose.translation().z());
  EXPECT_NEAR(z_max, control::SwingFootParams{}.step_height, 0.01);
}

TEST(SwingFootParams, RejectsAnUnknownInterpolation) {
  auto c = stylewalk::io::Config::fromString("[control.swing_foot]\ninterpolation = \"bezier\"\n");
  EXPECT_THROW(control::SwingFootParams::fromConfig(c), stylewalk::io::InputError);
}
