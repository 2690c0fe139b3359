// RobotModel against finite differences and against MuJoCo's own subtree momenta.
#include <gtest/gtest.h>

#include <random>

#include "stylewalk/robot/Posture.hpp"

namespace robot = stylewalk::robot;
using robot::DofVector;
using robot::JointVector;

namespace {

struct State {
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  JointVector s;
};

State randomState(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  State x;
  x.p = Eigen::Vector3d(u(rng), u(rng), 0.8 + 0.1 * u(rng));
  x.q = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
  x.s = robot::initialPosture() + 0.3 * JointVector::NullaryExpr([&] { return u(rng); });
  return x;
}

// Moves the state by nu * h: base position, base orientation (world-frame angular velocity), joints.
State integrate(const State& x, const DofVector& nu, double h) {
  State y = x;
  y.p += h * nu.head<3>();
  const Eigen::Vector3d w = h * nu.segment<3>(3);
  if (w.norm() > 0) y.q = Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())) * x.q;
  y.s += h * nu.tail<robot::kJoints>();
  return y;
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

class RobotModelTest : public ::testing::Test {
 protected:
  robot::RobotModel model{robot::loadModel(robot::defaultModelPath())};
  std::mt19937 rng{42};
  void set(const State& x) { model.setState(x.p, x.q, x.s); }
};

}  // namespace

TEST_F(RobotModelTest, FrameJacobiansMatchFiniteDifferences) {
  const double h = 1e-6;
  for (int trial = 0; trial < 3; ++trial) {
    const State x = randomState(rng);
    for (const char* name : {"l_sole", "r_sole", "chest", "root_link", "l_forearm", "r_arm_ft", "head"}) {
      set(x);
      const robot::Frame f = model.frame(name);
      robot::Jacobian J;
      model.frameJacobian(f, J);
      for (int k = 0; k < robot::kDofs; ++k) {
        const DofVector e = DofVector::Unit(k);
        set(integrate(x, e, h));
        const Eigen::Isometry3d Hp = model.framePose(f);
        set(integrate(x, e, -h));
        const Eigen::Isometry3d Hm = model.framePose(f);
        const Eigen::Vector3d v = (Hp.translation() - Hm.translation()) / (2 * h);
        const Eigen::Vector3d w = rotationLog(Hp.linear() * Hm.linear().transpose()) / (2 * h);
        EXPECT_LT((v - J.col(k).head<3>()).norm(), 1e-6) << name << " dof " << k;
        EXPECT_LT((w - J.col(k).tail<3>()).norm(), 1e-6) << name << " dof " << k;
      }
    }
  }
}

TEST_F(RobotModelTest, ComJacobianMatchesFiniteDifferencesAndTheMomentumMatrix) {
  const double h = 1e-6;
  const State x = randomState(rng);
  set(x);
  robot::ComJacobian Jc;
  model.comJacobian(Jc);
  robot::Jacobian A;
  model.centroidalMomentumMatrix(A);
  EXPECT_LT((A.topRows<3>() / model.totalMass() - Jc).norm(), 1e-10);
  for (int k = 0; k < robot::kDofs; ++k) {
    set(integrate(x, DofVector::Unit(k), h));
    const Eigen::Vector3d cp = model.comPosition();
    set(integrate(x, DofVector::Unit(k), -h));
    const Eigen::Vector3d cm = model.comPosition();
    EXPECT_LT(((cp - cm) / (2 * h) - Jc.col(k)).norm(), 1e-6) << "dof " << k;
  }
}

TEST_F(RobotModelTest, ComVelocityAndMomentumAgreeWithMujocoSubtreeMomenta) {
  std::uniform_real_distribution<double> u(-1, 1);
  const mjModel* m = &model.mj();
  robot::MjDataPtr d(mj_makeData(m));
  for (int trial = 0; trial < 5; ++trial) {
    const State x = randomState(rng);
    robot::Vector6d twist = robot::Vector6d::NullaryExpr([&] { return u(rng); });
    const JointVector ds = JointVector::NullaryExpr([&] { return 2 * u(rng); });
    model.setState(x.p, x.q, twist, x.s, ds);
    robot::ComJacobian Jc;
    model.comJacobian(Jc);
    DofVector nu;
    nu << twist, ds;
    EXPECT_LT((model.comVelocity() - Jc * nu).norm(), 1e-12);

    // Independent path: MuJoCo's qpos/qvel (angular base velocity in the base frame) and mj_subtreeVel.
    Eigen::Map<Eigen::Vector3d>(d->qpos) = x.p;
    const Eigen::Quaterniond q = x.q.normalized();
    d->qpos[3] = q.w(), d->qpos[4] = q.x(), d->qpos[5] = q.y(), d->qpos[6] = q.z();
    Eigen::Map<Eigen::Vector3d>(d->qvel) = twist.head<3>();
    Eigen::Map<Eigen::Vector3d>(d->qvel + 3) = q.toRotationMatrix().transpose() * twist.tail<3>();
    for (int i = 0; i < robot::kJoints; ++i) {
      d->qpos[model.qposAddress(i)] = x.s[i];
      d->qvel[model.dofAddress(i)] = ds[i];
    }
    mj_forward(m, d.get());
    mj_subtreeVel(m, d.get());
    const int root = mj_name2id(m, mjOBJ_BODY, "root_link");
    const Eigen::Vector3d linvel = Eigen::Map<const Eigen::Vector3d>(d->subtree_linvel + 3 * root);
    const Eigen::Vector3d angmom = Eigen::Map<const Eigen::Vector3d>(d->subtree_angmom + 3 * root);
    const robot::Vector6d h = model.centroidalMomentum();
    EXPECT_LT((model.comVelocity() - linvel).norm(), 1e-9);
    EXPECT_LT((h.head<3>() - model.totalMass() * linvel).norm(), 1e-8);
    EXPECT_LT((h.tail<3>() - angmom).norm(), 1e-8) << h.tail<3>().transpose() << " vs " << angmom.transpose();
  }
}

TEST_F(RobotModelTest, UnknownFrameIsAnError) {
  EXPECT_THROW(model.frame("no_such_frame"), std::exception);
}

// The sole's size is the foot box of the MJCF (both feet alike), what the measured ZMP and the contact
// statistics use.
TEST_F(RobotModelTest, SoleHalfSizeIsTheFootBoxOfTheModel) {
  const Eigen::Vector2d half = model.soleHalfSize();
  EXPECT_DOUBLE_EQ(half.x(), 0.118125);
  EXPECT_DOUBLE_EQ(half.y(), 0.05);
}
