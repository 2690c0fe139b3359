#include <gtest/gtest.h>

#include "stylewalk/control/ComZmpController.hpp"
#include "stylewalk/control/FootAdmittance.hpp"

namespace control = stylewalk::control;

TEST(ComZmpController, ImplementsTheControlLaw) {
  control::ComZmpParams p;
  p.com_gain = {4, 3};
  p.zmp_gain = {0.5, 0.2};
  control::ComZmpController c(p);
  const Eigen::Vector2d v = c.step({0.1, 0.0}, {0.2, 0.0}, {0.05, 0.02}, {0.08, 0.01}, {0.06, 0.0}, 0.0);
  // pdot* = pdot_ref - K_zmp (zmp_ref - zmp) + K_G (p_ref - p)
  EXPECT_NEAR(v.x(), 0.2 - 0.5 * (0.05 - 0.06) + 4 * (0.1 - 0.08), 1e-12);
  EXPECT_NEAR(v.y(), 0.0 - 0.2 * (0.02 - 0.0) + 3 * (0.0 - 0.01), 1e-12);
  // gains act in the heading frame: rotated problem, rotated answer
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(M_PI / 2).toRotationMatrix();
  const Eigen::Vector2d w = c.step(R * Eigen::Vector2d(0.1, 0.0), R * Eigen::Vector2d(0.2, 0.0),
                                   R * Eigen::Vector2d(0.05, 0.02), R * Eigen::Vector2d(0.08, 0.01),
                                   R * Eigen::Vector2d(0.06, 0.0), M_PI / 2);
  EXPECT_LT((w - R * v).norm(), 1e-12);
}

TEST(MeasuredZmp, FromTwoFeetWithSaturation) {
  Eigen::Isometry3d sole[2] = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  sole[0].translation() = Eigen::Vector3d(0, 0.1, 0);
  sole[1].translation() = Eigen::Vector3d(0, -0.1, 0);
  // left: 300 N with its CoP at (0.02, -0.01) in the sole; right: 100 N at the sole origin
  Eigen::Vector3d f[2] = {{0, 0, 300}, {0, 0, 100}};
  Eigen::Vector3d tau[2] = {{300 * -0.01, -300 * 0.02, 0}, {0, 0, 0}};
  Eigen::Vector2d zmp;
  const control::FootRectangle rect{0.118, 0.05};
  ASSERT_TRUE(control::measuredZmp(f, tau, sole, rect, 10, zmp));
  EXPECT_NEAR(zmp.x(), 0.75 * 0.02, 1e-12);
  EXPECT_NEAR(zmp.y(), 0.75 * 0.09 + 0.25 * -0.1, 1e-12);
  tau[0] = {0, -300 * 0.5, 0};  // a CoP 0.5 m ahead is saturated to the toe
  ASSERT_TRUE(control::measuredZmp(f, tau, sole, rect, 10, zmp));
  EXPECT_NEAR(zmp.x(), 0.75 * rect.half_length, 1e-12);
  f[0].z() = f[1].z() = 1;  // unloaded feet
  EXPECT_FALSE(control::measuredZmp(f, tau, sole, rect, 10, zmp));
}

TEST(FootAdmittance, TheOverloadedFootRisesInDoubleSupport) {
  control::FootAdmittance adm;
  control::FootState feet[2];
  feet[0].pose.translation() = Eigen::Vector3d(0, 0.1, 0);
  feet[1].pose.translation() = Eigen::Vector3d(0, -0.1, 0);
  control::FootWrench w[2];
  w[0].force.z() = 400, w[1].force.z() = 150;  // the ZMP reference is in the middle: the left foot pushes too much
  for (int k = 0; k < 50; ++k) {
    control::FootState f[2] = {feet[0], feet[1]};
    adm.step(f, w, Eigen::Vector2d::Zero(), 550, 0.002);
    if (k == 49) {
      EXPECT_GT(f[0].pose.translation().z(), 0.0);
      EXPECT_LT(f[1].pose.translation().z(), 0.0);
    }
  }
  feet[1].in_contact = false;  // single support: the offset only leaks back
  control::FootState f[2] = {feet[0], feet[1]};
  adm.step(f, w, Eigen::Vector2d::Zero(), 550, 0.002);
  EXPECT_EQ(f[1].pose.translation().z(), 0.0);  // a swinging foot keeps its plan
}

// Foot roll damping: a stance sole pressed onto its outer (+y) edge while the desired ZMP is at its centre turns
// about its x axis so that edge rises; with the torque matching the desired centre of pressure the tilt leaks back.
TEST(FootAdmittance, FootRollDampingTurnsASolePressedOnItsEdgeBackFlat) {
  control::FootAdmittanceParams p;
  p.torque_gain = 0.003;
  control::FootAdmittance adm(p);
  control::FootState feet[2];
  feet[0].pose.translation() = Eigen::Vector3d(0, 0.1, 0);
  feet[1].in_contact = false;  // the right foot swings
  control::FootWrench w[2];
  w[0].force.z() = 550, w[0].torque.x() = 550 * 0.045;  // centre of pressure 4.5 cm out, near the edge
  control::FootState f[2];
  for (int k = 0; k < 100; ++k) {
    f[0] = feet[0], f[1] = feet[1];
    adm.step(f, w, Eigen::Vector2d(0, 0.1), 550, 0.002);  // desired: the foot's centre
  }
  const Eigen::Vector3d outer_edge = f[0].pose * Eigen::Vector3d(0, 0.05, 0);
  EXPECT_GT(outer_edge.z(), 3e-4);  // the loaded edge is lifted (0.6 mm after 0.2 s)
  EXPECT_NEAR(f[1].pose.translation().z(), 0.0, 1e-12);
  w[0].torque.x() = 0;  // centre of pressure where desired: only the leak
  for (int k = 0; k < 2000; ++k) {
    f[0] = feet[0], f[1] = feet[1];
    adm.step(f, w, Eigen::Vector2d(0, 0.1), 550, 0.002);
  }
  EXPECT_LT((f[0].pose * Eigen::Vector3d(0, 0.05, 0)).z(), 1e-4);
  // off (torque gain 0): the sole keeps its plan
  control::FootAdmittanceParams off_params;
  off_params.torque_gain = 0;
  control::FootAdmittance off(off_params);
  f[0] = feet[0], f[1] = feet[1];
  w[0].torque.x() = 550 * 0.045;
  off.step(f, w, Eigen::Vector2d(0, 0.1), 550, 0.002);
  EXPECT_TRUE(f[0].pose.linear().isIdentity(1e-12));
}
