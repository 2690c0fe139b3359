#include <gtest/gtest.h>

#include "stylewalk/estimation/ExternalWrench.hpp"

namespace est = stylewalk::estimation;

namespace {
constexpr double kMass = 56.0, kDt = 0.002;

// A robot standing still: each foot carries half the weight plus a sensor bias; the right arm's F/T sensor reads
// the arm's weight; `push` (N, world) acts on the right hand from t = 1 s (the feet take it up).
est::WrenchReadings readings(double t, const Eigen::Vector3d& push) {
  est::WrenchReadings r;
  const Eigen::Vector3d bias(1.5, -0.5, 3.0), on = t >= 1.0 ? push : Eigen::Vector3d::Zero();
  for (int k = 0; k < 2; ++k) {
    r.sole_rotation[k].setIdentity();
    r.foot_force[k] = Eigen::Vector3d(0, 0, kMass * 9.81 / 2) + bias - on / 2;
    r.arm_frame[k].setIdentity();
    r.arm_frame[k].translation() = Eigen::Vector3d(0.1, k == 0 ? 0.2 : -0.2, 1.2);
    r.arm_force[k] = Eigen::Vector3d(0, 0, -20) + (k == 1 ? on : Eigen::Vector3d::Zero());
  }
  r.com = Eigen::Vector3d(0, 0, 0.7);
  r.com_velocity.setZero();
  return r;
}

// Stands until 0.8 s (learning the biases from 0.3 s), then runs to `until`; returns the estimator.
est::ExternalWrenchEstimator run(est::ExternalWrenchParams::Source source, const Eigen::Vector3d& push, double until,
                                 est::WrenchReadings& last) {
  est::ExternalWrenchParams p;
  p.source = source;
  est::ExternalWrenchEstimator e(p, 10, 0.02, kMass, kDt);
  for (double t = 0; t < until; t += kDt) {
    last = readings(t, push);
    e.step(last, t < 0.8, t >= 0.3);
  }
  return e;
}
}  // namespace

TEST(ExternalWrench, StandingBiasesGiveNoForce) {
  est::WrenchReadings r;
  for (auto source : {est::ExternalWrenchParams::Source::Momentum, est::ExternalWrenchParams::Source::ArmFt}) {
    const auto e = run(source, Eigen::Vector3d::Zero(), 0.95, r);
    EXPECT_LT(e.force().norm(), 1e-3) << "the foot and arm biases are learnt, not taken for a push";
    EXPECT_LT(e.torque(r).norm(), 1e-6);
  }
}

TEST(ExternalWrench, BothSourcesSeeAPushOnTheArmAndOnlyTheArmsGiveATorque) {
  const Eigen::Vector3d push(30, -10, 0);
  est::WrenchReadings r;
  const auto momentum = run(est::ExternalWrenchParams::Source::Momentum, push, 1.5, r);
  EXPECT_NEAR(momentum.force().x(), push.x() / kMass, 0.02);
  EXPECT_NEAR(momentum.force().y(), push.y() / kMass, 0.02);
  EXPECT_EQ(momentum.force().z(), 0.0);  // horizontal only
  EXPECT_EQ(momentum.torque(r), Eigen::Vector3d::Zero());
  const auto arm = run(est::ExternalWrenchParams::Source::ArmFt, push, 1.5, r);
  EXPECT_NEAR((arm.force() - push / kMass).norm(), 0.0, 1e-3);
  EXPECT_NEAR((arm.torque(r) - (r.arm_frame[1].translation() - r.com).cross(push / kMass)).norm(), 0.0, 1e-3);
  EXPECT_NEAR(arm.observed().x(), push.x() / kMass, 0.02);  // the observer runs with either source
}

TEST(ExternalWrench, AnUnknownSourceIsAConfigErrorNamingTheKey) {
  auto c = stylewalk::io::Config::fromString("[estimation]\nexternal_force_source = \"feet\"\n");
  try {
    est::ExternalWrenchParams::fromConfig(c);
    FAIL() << "accepted";
  } catch (const stylewalk::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimation.external_force_source"), std::string::npos) << e.what();
  }
}
