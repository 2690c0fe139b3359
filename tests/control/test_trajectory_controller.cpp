#include <gtest/gtest.h>

#include "stylewalk/control/TrajectoryController.hpp"
#include "stylewalk/math/SO3.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace control = stylewalk::control;
namespace robot = stylewalk::robot;

namespace {

// Standing still, both feet down, the CoM where it is, the nominal posture leaning the torso forward by `lean`
// rad: the layer's chest after 2 s of ticks, as its pitch against gravity.
double chestPitchAfter(bool from_posture, double lean) {
  const auto model = robot::loadModel(robot::defaultModelPath());
  robot::RobotModel kin(model);
  const robot::JointVector s0 = robot::initialPosture();
  const Eigen::Isometry3d base = robot::standingBasePose(kin, s0);
  kin.setState(base.translation(), Eigen::Quaterniond(base.linear()), s0);
  control::Plan plan;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Isometry3d sole = kin.framePose(kin.frame(f == 0 ? "l_sole" : "r_sole"));
    plan.feet[f].steps.push_back({sole.translation(), stylewalk::math::yawOf(sole.linear()), -1.0, 1e9});
  }
  control::CentroidalSample c;
  c.com = kin.comPosition();
  c.zmp = c.com.head<2>();
  plan.centroidal.samples = {c, c};
  plan.centroidal.dt = 100;
  plan.posture = s0;
  plan.posture[kin.jointIndex("torso_pitch")] += lean;
  control::TrajectoryControlParams p;
  p.chest_tilt_from_posture = from_posture;
  p.measured_tilt = p.estimated_base = false;
  control::TrajectoryController layer(model, p);
  layer.reset(base, s0);
  control::ControlFeedback fb;
  fb.com_xy = c.com.head<2>();
  for (int k = 0; k < 1000; ++k) layer.step(plan, 0.002 * k, fb, 0.002);
  const auto& ik = layer.ik();
  kin.setState(ik.base().translation(), Eigen::Quaterniond(ik.base().linear()), ik.joints());
  const Eigen::Vector3d up = kin.framePose(kin.frame("chest")).linear() * Eigen::Vector3d::UnitZ();
  kin.setState(base.translation(), Eigen::Quaterniond(base.linear()), s0);
  const Eigen::Vector3d up0 = kin.framePose(kin.frame("chest")).linear() * Eigen::Vector3d::UnitZ();
  return std::atan2(up.x(), up.z()) - std::atan2(up0.x(), up0.z());
}

}  // namespace

// The network's torso lean is part of its style: with chest_tilt_from_posture the chest leans with the nominal
// posture; without, the chest task holds the standing tilt against the postural.
TEST(TrajectoryController, TheChestLeansWithTheNominalPostureWhenAsked) {
  const double lean = 0.2;
  const double with = chestPitchAfter(true, lean), without = chestPitchAfter(false, lean);
  EXPECT_NEAR(with, lean, 0.05);
  EXPECT_LT(std::abs(without), 0.5 * lean);
  EXPECT_NEAR(chestPitchAfter(true, 0.0), 0.0, 0.01);  // no lean asked, none made
}
