#include <gtest/gtest.h>

#include "stylewalk/generation/MannSchedule.hpp"

namespace gen = stylewalk::generation;
namespace io = stylewalk::io;

TEST(RegenerationSchedule, PaperNumbers) {
  const auto robot = gen::regenerationSchedule(0.05, 0.02, 3);  // paper III-E
  EXPECT_NEAR(robot.period, 0.3, 1e-12);
  EXPECT_EQ(robot.merge_index, 5);
  const auto same = gen::regenerationSchedule(0.06, 0.02, 3);
  EXPECT_NEAR(same.period, 0.06, 1e-12);
  EXPECT_EQ(same.merge_index, 1);
  const auto sim = gen::regenerationSchedule(0.06, 0.02, 4);  // the authors' simulation
  EXPECT_NEAR(sim.period, 0.24, 1e-12);
  EXPECT_EQ(sim.merge_index, 3);
  EXPECT_THROW(gen::regenerationSchedule(0, 0.02, 3), io::InputError);
}

TEST(ContactTrigger, SwitchesOnlyAfterTheHeightStaysAcrossTheThresholdLongEnough) {
  gen::ContactTriggerParams p;  // 0.02 m, 0.04 s
  gen::ContactTrigger t(p, true);
  EXPECT_TRUE(t.update(0.05, 0.0, 0.02));   // lifted for 0.02 s: still in contact
  EXPECT_TRUE(t.update(0.00, 0.0, 0.02));   // back down: the count restarts
  EXPECT_TRUE(t.update(0.05, 0.0, 0.02));
  EXPECT_FALSE(t.update(0.05, 0.0, 0.02));  // 0.04 s above: released
  EXPECT_FALSE(t.update(0.01, 0.0, 0.02));  // 0.02 s at or below: not yet
  EXPECT_TRUE(t.update(0.02, 0.0, 0.02));   // 0.04 s: contact (the threshold itself counts)
}

TEST(ContactTrigger, HysteresisBetweenTheTwoHeights) {
  gen::ContactTriggerParams p;
  p.contact_height = 0.01, p.release_height = 0.03, p.switch_on_after = 0, p.switch_off_after = 0;
  gen::ContactTrigger t(p, false);
  EXPECT_FALSE(t.update(0.02, 0.0, 0.02));  // between the two: stays swinging
  EXPECT_TRUE(t.update(0.005, 0.0, 0.02));
  EXPECT_TRUE(t.update(0.02, 0.0, 0.02));   // between the two: stays in contact
  EXPECT_FALSE(t.update(0.04, 0.0, 0.02));
  p.release_height = 0.0;
  EXPECT_THROW(gen::ContactTrigger(p, false), io::InputError);
  p.release_height = 0.03, p.switch_on_after = -1;
  EXPECT_THROW(p.validate(), io::InputError);
}

TEST(Resampling, FirstOrderOntoTheMpcKnots) {
  // knots every eta T_DNN = 60 ms, MPC knots every 50 ms
  std::vector<Eigen::VectorXd> knots;
  for (int i = 0; i < 5; ++i) knots.push_back(Eigen::Vector2d(0.06 * i, 1.0));  // x = t: linear is exact
  const auto r = gen::resampleLinear(knots, 0.06, 0.05, 0.3);
  ASSERT_EQ(r.size(), 7u);
  for (size_t k = 0; k < 5; ++k) EXPECT_NEAR(r[k][0], 0.05 * static_cast<double>(k), 1e-12) << k;
  EXPECT_NEAR(r[6][0], 0.24, 1e-12);  // past the last knot (0.24 s): held
  EXPECT_DOUBLE_EQ(r[3][1], 1.0);
  EXPECT_THROW(gen::resampleLinear({}, 0.06, 0.05, 1), std::invalid_argument);
}

TEST(ContactTrigger, AFootSlidingFasterThanTheReleaseSpeedLeavesContactAndLandsOnceSlow) {
  gen::ContactTriggerParams p;  // 0.02 m, 0.04 s
  p.release_speed = 0.9, p.contact_speed = 0.45;
  gen::ContactTrigger t(p, true);
  EXPECT_TRUE(t.update(0.005, 0.5, 0.02));    // slow: stays
  EXPECT_TRUE(t.update(0.005, 1.5, 0.02));    // sliding for 0.02 s
  EXPECT_FALSE(t.update(0.005, 1.5, 0.02));   // 0.04 s: a shuffled step, below the release height
  EXPECT_FALSE(t.update(0.0, 0.6, 0.02));     // down but faster than the contact speed: still swinging
  EXPECT_FALSE(t.update(0.0, 0.3, 0.02));
  EXPECT_TRUE(t.update(0.0, 0.3, 0.02));      // slow and down for 0.04 s: lands
  p.release_speed = 0;                        // height only: sliding does not count
  gen::ContactTrigger h(p, true);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(h.update(0.005, 5.0, 0.02));
  p.release_speed = 0.4;                      // contact speed above the release speed
  EXPECT_THROW(p.validate(), io::InputError);
}
