#include <gtest/gtest.h>

#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace gen = stylewalk::generation;
namespace robot = stylewalk::robot;

namespace {
gen::SimplePlan makePlan(const gen::SimplePlannerParams& p = {}) {
  return gen::planFromStandingPosture(p, robot::loadModel(robot::defaultModelPath()));
}
}  // namespace

TEST(SimplePlanner, ScriptedSequenceForwardTurnLateralStop) {
  const gen::SimplePlannerParams p;
  const auto plan = makePlan(p);
  const auto& L = plan.plan.feet[0].steps;
  const auto& R = plan.plan.feet[1].steps;
  EXPECT_EQ(static_cast<int>(L.size() + R.size()) - 2, plan.swings);
  EXPECT_GE(plan.swings, p.forward_steps + 6 + 2 * p.lateral_steps);
  // the feet alternate: each swing lifts after the previous landing plus double support
  std::vector<std::pair<double, double>> swings;  // (lift, land)
  for (const auto* seq : {&L, &R})
    for (size_t i = 1; i < seq->size(); ++i) swings.push_back({(*seq)[i - 1].t_off, (*seq)[i].t_on});
  std::sort(swings.begin(), swings.end());
  for (size_t i = 1; i < swings.size(); ++i) EXPECT_NEAR(swings[i].first - swings[i - 1].second, p.double_support_time, 1e-9);
  // forward speed of the straight part and the final heading
  const double t_straight = p.initial_wait + p.forward_steps * (p.swing_time + p.double_support_time);
  const auto at = plan.plan.centroidal.at(t_straight);
  EXPECT_GT(at.com.x() / (t_straight - p.initial_wait), 0.15);
  EXPECT_NEAR(L.back().yaw, L.front().yaw + M_PI / 2 - (L.front().yaw - R.front().yaw) / 2, 1e-9);
  EXPECT_NEAR(L.back().yaw, R.back().yaw, 1e-9);
}

TEST(SimplePlanner, CentroidalReferenceStartsAndEndsAtRestOverTheFeet) {
  const auto plan = makePlan();
  const auto& c = plan.plan.centroidal;
  EXPECT_LT(c.samples.front().com_vel.norm(), 0.01);
  const auto end = c.at(plan.end_time);
  EXPECT_LT(end.com_vel.norm(), 1e-3);
  const Eigen::Vector2d mid = 0.5 * (plan.plan.feet[0].steps.back().position + plan.plan.feet[1].steps.back().position).head<2>();
  EXPECT_LT((end.com.head<2>() - mid).norm(), 2e-3);
  EXPECT_NEAR(end.com.z(), 0.70, 1e-9);
  // in single support the ZMP reference is on the stance foot
  int single = 0;
  for (double t = 0.005; t < plan.end_time; t += 0.01) {
    const int l = plan.plan.feet[0].activeAt(t), r = plan.plan.feet[1].activeAt(t);
    if ((l >= 0) == (r >= 0)) continue;
    const auto& f = l >= 0 ? plan.plan.feet[0].steps[l] : plan.plan.feet[1].steps[r];
    EXPECT_LT((c.at(t).zmp - f.position.head<2>()).norm(), 1e-6) << t;
    ++single;
  }
  EXPECT_GT(single, 1000);
}
