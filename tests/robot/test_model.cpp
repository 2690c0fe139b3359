// The shipped MJCF against the facts in ../shared/robot: mass, CoM height, symmetry, flat soles.
#include <gtest/gtest.h>

#include "stylewalk/robot/Posture.hpp"

namespace robot = stylewalk::robot;

namespace {
robot::RobotModel makeModel() { return robot::RobotModel(robot::loadModel(robot::defaultModelPath())); }
}  // namespace

TEST(ErgoCubModel, TotalMass) {
  EXPECT_NEAR(makeModel().totalMass(), 56.65, 0.05);
}

TEST(ErgoCubModel, JointsInPaperOrderWithSn001Limits) {
  auto m = makeModel();
  EXPECT_EQ(m.jointIndex("torso_pitch"), 12);
  EXPECT_EQ(m.jointIndex("r_elbow"), 25);
  EXPECT_NEAR(m.jointLower()[m.jointIndex("l_knee")], -1.8326, 1e-4);
  EXPECT_NEAR(m.jointUpper()[m.jointIndex("l_hip_pitch")], 1.9199, 1e-4);
  EXPECT_THROW(m.jointIndex("l_wrist_pitch"), std::exception);
}

TEST(ErgoCubModel, InitialPostureCoMHeightAndFlatSoles) {
  auto m = makeModel();
  const robot::JointVector s = robot::initialPosture();
  EXPECT_TRUE(((s.array() >= m.jointLower().array()) && (s.array() <= m.jointUpper().array())).all());
  const auto H = robot::standingBasePose(m, s);
  m.setState(H.translation(), Eigen::Quaterniond(H.linear()), s);
  const auto l = m.framePose(m.frame("l_sole")), r = m.framePose(m.frame("r_sole"));
  EXPECT_NEAR(l.translation().z(), 0.0, 1e-3);
  EXPECT_NEAR(r.translation().z(), 0.0, 1e-3);
  EXPECT_GT(l.linear().col(2).z(), std::cos(0.2 * M_PI / 180));  // within 0.2 deg of level
  EXPECT_GT(r.linear().col(2).z(), std::cos(0.2 * M_PI / 180));
  const double com_z = m.comPosition().z();
  EXPECT_GT(com_z, 0.71);
  EXPECT_LT(com_z, 0.73);
  // the CoM projects between the feet
  EXPECT_LT(std::abs(m.comPosition().y()), 0.05);
}

TEST(ErgoCubModel, ZeroPoseCoMHeightMatchesTheFacts) {
  auto m = makeModel();
  m.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), robot::JointVector::Zero());
  const double sole_z = m.framePose(m.frame("l_sole")).translation().z();
  EXPECT_NEAR(sole_z, -0.7793, 1e-4);
  EXPECT_NEAR(m.comPosition().z() - sole_z, 0.7200, 1e-3);
}

TEST(ErgoCubModel, LeftRightSymmetry) {
  auto m = makeModel();
  m.setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), robot::JointVector::Zero());
  const mjModel& mj = m.mj();
  int pairs = 0;
  for (int b = 1; b < mj.nbody; ++b) {
    const std::string name = mj_id2name(&mj, mjOBJ_BODY, b);
    if (name.rfind("l_", 0) != 0) continue;
    const auto right = "r_" + name.substr(2);
    const int rb = mj_name2id(&mj, mjOBJ_BODY, right.c_str());
    ASSERT_GE(rb, 0) << right;
    EXPECT_NEAR(mj.body_mass[b], mj.body_mass[rb], 0.02) << name;
    const auto pl = m.framePose(m.frame(name)).translation(), pr = m.framePose(m.frame(right)).translation();
    EXPECT_NEAR(pl.x(), pr.x(), 3e-3) << name;
    EXPECT_NEAR(pl.y(), -pr.y(), 3e-3) << name;
    EXPECT_NEAR(pl.z(), pr.z(), 3e-3) << name;
    ++pairs;
  }
  EXPECT_EQ(pairs, 11);  // per side: 6 leg bodies, the foot, 4 arm bodies
  EXPECT_NEAR(m.comPosition().y(), 0.0, 1e-3);
}
