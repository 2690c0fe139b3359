#include <gtest/gtest.h>

#include "stylewalk/control/QpInverseKinematics.hpp"
#include "stylewalk/math/SO3.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace control = stylewalk::control;
namespace robot = stylewalk::robot;

namespace {

struct IkFixture : ::testing::Test {
  robot::MjModelPtr model = robot::loadModel(robot::defaultModelPath());
  control::QpInverseKinematics ik{model};
  control::IkTargets targets;
  robot::RobotModel kin{model};
  Eigen::Vector3d com0;

  void SetUp() override {
    const robot::JointVector s0 = robot::initialPosture();
    const Eigen::Isometry3d base = robot::standingBasePose(kin, s0);
    ik.reset(base, s0);
    kin.setState(base.translation(), Eigen::Quaterniond(base.linear()), s0);
    targets.feet[0].pose = kin.framePose(kin.frame("l_sole"));
    targets.feet[1].pose = kin.framePose(kin.frame("r_sole"));
    com0 = kin.comPosition();
    targets.com_xy = com0.head<2>();
    targets.root_z = base.translation().z();
    targets.chest = kin.framePose(kin.frame("chest")).linear();
    targets.root = base.linear();
    targets.posture = s0;
  }
  Eigen::Isometry3d pose(const char* frame) {
    kin.setState(ik.base().translation(), Eigen::Quaterniond(ik.base().linear()), ik.joints());
    return kin.framePose(kin.frame(frame));
  }
};

}  // namespace

TEST_F(IkFixture, HardTasksAreTrackedAndJointLimitsHold) {
  targets.com_xy += Eigen::Vector2d(0.01, 0.03);  // shift the CoM over the left foot
  targets.root_z -= 0.02;                          // and lower the pelvis
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(ik.step(targets, 0.002), stylewalk::math::QpStatus::Optimal);
    const auto& s = ik.joints();
    ASSERT_TRUE(((s.array() >= ik.model().jointLower().array()) && (s.array() <= ik.model().jointUpper().array())).all());
  }
  EXPECT_LT((pose("l_sole").translation() - targets.feet[0].pose.translation()).norm(), 1e-4);
  EXPECT_LT((pose("r_sole").translation() - targets.feet[1].pose.translation()).norm(), 1e-4);
  kin.setState(ik.base().translation(), Eigen::Quaterniond(ik.base().linear()), ik.joints());
  EXPECT_LT((kin.comPosition().head<2>() - targets.com_xy).norm(), 1e-4);
  EXPECT_NEAR(ik.base().translation().z(), targets.root_z, 1e-4);
  EXPECT_EQ(ik.failures(), 0);
}

TEST_F(IkFixture, APosturalBeyondALimitStopsAtTheLimit) {
  const int elbow = ik.model().jointIndex("l_elbow");
  targets.posture[elbow] = 10.0;  // far beyond the 2.09 rad limit
  double max_speed = 0;
  for (int k = 0; k < 1500; ++k) {
    const double before = ik.joints()[elbow];
    ASSERT_EQ(ik.step(targets, 0.002), stylewalk::math::QpStatus::Optimal);
    max_speed = std::max(max_speed, std::abs(ik.joints()[elbow] - before) / 0.002);
    ASSERT_LE(ik.joints()[elbow], ik.model().jointUpper()[elbow]);
  }
  EXPECT_NEAR(ik.joints()[elbow], ik.model().jointUpper()[elbow], 1e-3);
  EXPECT_LE(max_speed, control::IkParams{}.max_joint_velocity + 1e-9);
}

TEST_F(IkFixture, AnUnreachableTargetFallsBackWithoutNaN) {
  targets.com_xy += Eigen::Vector2d(3.0, 0.0);  // 3 m away: the hard CoM task cannot be met within the speed limits
  for (int k = 0; k < 50; ++k) ik.step(targets, 0.002);
  EXPECT_GT(ik.failures(), 0);
  EXPECT_TRUE(ik.joints().allFinite());
  EXPECT_TRUE(ik.velocity().allFinite());
  EXPECT_LE(ik.velocity().tail<robot::kJoints>().cwiseAbs().maxCoeff(), control::IkParams{}.max_joint_velocity + 1e-9);
}

// control.estimated_base: the IK's model jumps to the estimator's pose, and its hard tasks then correct the feet
// and CoM from where the robot is, not from where the IK had integrated itself.
TEST_F(IkFixture, AnEstimatedBaseIsWhereTheHardTasksCorrectFrom) {
  Eigen::Isometry3d estimated = ik.base();
  estimated.translation() += Eigen::Vector3d(0.01, 0.02, 0);
  estimated.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix() * estimated.linear();
  ik.setBase(estimated);
  EXPECT_LT((ik.base().translation() - estimated.translation()).norm(), 1e-12);
  EXPECT_LT((ik.base().linear() - estimated.linear()).norm(), 1e-12);
  const double foot0 = (pose("l_sole").translation() - targets.feet[0].pose.translation()).norm();
  EXPECT_GT(foot0, 0.015);  // the feet moved with the base
  for (int i = 0; i < 100; ++i) ASSERT_EQ(ik.step(targets, 0.002), stylewalk::math::QpStatus::Optimal);
  // foot_kp_linear 10 /s over 0.2 s: the error decays to e^-2 of its start
  EXPECT_LT((pose("l_sole").translation() - targets.feet[0].pose.translation()).norm(), 0.2 * foot0);
  EXPECT_LT((pose("r_sole").translation() - targets.feet[1].pose.translation()).norm(), 0.2 * foot0);
}

// The root yaw task turns the pelvis towards its target yaw; the hip-yaw weight holds the hip yaws at the
// postural when the pelvis is asked to turn.
TEST_F(IkFixture, RootYawTaskAndHipYawWeight) {
  const auto yawAfter = [&](const control::IkParams& p, double* hip) {
    control::QpInverseKinematics q(model, p);
    const robot::JointVector s0 = robot::initialPosture();
    q.reset(robot::standingBasePose(kin, s0), s0);
    control::IkTargets t = targets;
    t.root = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix() * targets.root;
    for (int k = 0; k < 500; ++k) q.step(t, 0.002);
    if (hip) *hip = std::abs(q.joints()[kin.jointIndex("l_hip_yaw")] - s0[kin.jointIndex("l_hip_yaw")]);
    return stylewalk::math::yawOf(q.base().linear()) - stylewalk::math::yawOf(targets.root);
  };
  control::IkParams free;  // root yaw free (the default)
  control::IkParams held;
  held.root_yaw_weight = 50;
  double hip_default = 0, hip_weighted = 0;
  EXPECT_LT(std::abs(yawAfter(free, nullptr)), 0.01);
  EXPECT_GT(yawAfter(held, &hip_default), 0.05);  // turned towards the 0.2 rad target, the hips yawing
  held.hip_yaw_joint_weight = 1e3;
  const double yaw_weighted = yawAfter(held, &hip_weighted);
  EXPECT_LT(hip_weighted, 0.5 * hip_default);
  control::IkParams yaw_only;
  yaw_only.root_yaw_weight = 50;
  EXPECT_LT(yaw_weighted, yawAfter(yaw_only, nullptr));  // stiffer hips: the pelvis turns less
}
