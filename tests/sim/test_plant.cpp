#include <gtest/gtest.h>

#include <cmath>

#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/sim/Plant.hpp"

namespace robot = stylewalk::robot;
namespace sim = stylewalk::sim;

namespace {
sim::Plant makePlant(sim::NoiseParams noise = sim::NoiseParams::none()) {
  sim::PlantParams p;
  p.noise = noise;
  return sim::Plant(robot::loadModel(robot::defaultModelPath()), p);
}
}  // namespace

TEST(Plant, ResetPutsBothSolesFlatOnTheGround) {
  auto plant = makePlant();
  robot::RobotModel kin(plant.model());
  const auto& t = plant.truth();
  kin.setState(t.base_pos, t.base_quat, t.s);
  for (const char* sole : {"l_sole", "r_sole"}) {
    const auto H = kin.framePose(kin.frame(sole));
    EXPECT_NEAR(H.translation().z(), 0.0, 1e-3) << sole;
    EXPECT_GT(H.linear()(2, 2), std::cos(0.2 * M_PI / 180)) << sole;
  }
  EXPECT_EQ(t.s, robot::initialPosture());
  EXPECT_FALSE(plant.fallen());
}

TEST(Plant, FootWrenchesCarryTheWeightAndMatchTheContacts) {
  auto plant = makePlant();
  const robot::JointVector s = robot::initialPosture();
  for (int k = 0; k < 500; ++k) plant.step(s);  // 1 s
  const auto& t = plant.truth();
  const double weight = 56.65 * 9.81;
  EXPECT_NEAR(t.l_contact_force.z() + t.r_contact_force.z(), weight, 0.01 * weight);
  // noise-free F/T (sole frame, nearly level) against the true contact forces
  EXPECT_NEAR(plant.sensors().l_foot.force.z(), t.l_contact_force.z(), 5.0);
  EXPECT_NEAR(plant.sensors().r_foot.force.z(), t.r_contact_force.z(), 5.0);
  EXPECT_EQ(t.l_contacts, 4);
  EXPECT_EQ(t.r_contacts, 4);
  // encoders without noise read the true joints
  EXPECT_LT((plant.sensors().s - t.s).norm(), 1e-12);
}

TEST(Plant, EncodersAreQuantisedAndNoisy) {
  sim::NoiseParams n;
  auto plant = makePlant(n);
  plant.step(robot::initialPosture());
  const auto& s = plant.sensors().s;
  for (int i = 0; i < robot::kJoints; ++i) {
    const double steps = s[i] / n.encoder_resolution_rad;
    EXPECT_NEAR(steps, std::round(steps), 1e-6);
    EXPECT_NEAR(s[i], plant.truth().s[i], n.encoder_resolution_rad + 6 * n.encoder_std_rad);
  }
}

// The physics-rate joint samples: one per physics step, the last one the controller's reading, and recording
// leaves the controller's readings unchanged.
TEST(Plant, RecordsOneJointSamplePerPhysicsStep) {
  sim::NoiseParams n;
  auto recorded = makePlant(n), plain = makePlant(n);
  recorded.recordJointSamples(true);
  robot::JointVector ref = robot::initialPosture();
  for (int k = 0; k < 50; ++k) {
    ref[3] += 0.002;  // bend the left knee: the joint moves
    recorded.step(ref);
    plain.step(ref);
    const auto& samples = recorded.jointSamples();
    ASSERT_EQ(samples.size(), static_cast<size_t>(recorded.params().substeps()));
    EXPECT_NEAR(samples.back().t, recorded.time(), 1e-12);
    EXPECT_NEAR(samples.back().t - samples.front().t, recorded.params().control_dt - recorded.params().physics_dt, 1e-12);
    EXPECT_EQ(samples.back().encoder, recorded.sensors().s);
    EXPECT_EQ(samples.back().s, recorded.truth().s);
    EXPECT_EQ(samples.back().ds, recorded.truth().ds);
    EXPECT_NE(samples.front().s[3], samples.back().s[3]);
    for (const auto& j : samples) EXPECT_LT((j.encoder - j.s).cwiseAbs().maxCoeff(), n.encoder_resolution_rad + 6 * n.encoder_std_rad);
    EXPECT_EQ(recorded.sensors().s, plain.sensors().s);
  }
  EXPECT_TRUE(plain.jointSamples().empty());
}

TEST(Plant, FtNoiseHasTheConfiguredSpread) {
  sim::NoiseParams n = sim::NoiseParams::none();
  n.ft_force_std_n = 2.0;
  auto noisy = makePlant(n);
  auto clean = makePlant();
  const robot::JointVector s = robot::initialPosture();
  double sum2 = 0;
  const int N = 400;
  for (int k = 0; k < N; ++k) {
    noisy.step(s);
    clean.step(s);
    const double e = noisy.sensors().l_foot.force.x() - clean.sensors().l_foot.force.x();
    sum2 += e * e;
  }
  EXPECT_NEAR(std::sqrt(sum2 / N), 2.0, 0.3);
}

TEST(Plant, PushIsAppliedInTheHeadingFrameForItsDuration) {
  auto plant = makePlant();
  plant.addPush({0.1, 50, 0.1, 90, "chest"});
  const robot::JointVector s = robot::initialPosture();
  const double yaw = [&] {
    const auto R = plant.truth().base_quat.toRotationMatrix();
    return std::atan2(R(1, 0), R(0, 0));
  }();
  double seen = 0;
  for (int k = 0; k < 150; ++k) {
    plant.step(s);
    const auto& f = plant.pushForce();
    if (f.norm() > 0) {
      seen += plant.params().control_dt;
      EXPECT_NEAR(f.norm(), 50, 1e-9);
      EXPECT_NEAR(std::atan2(f.y(), f.x()), yaw + M_PI / 2, 5e-3);  // heading at push start; settling turns it a little
    }
  }
  EXPECT_NEAR(seen, 0.1, 2.5e-3);
  EXPECT_THROW(plant.addPush({0, 1, 1, 0, "no_body"}), std::exception);
}

TEST(Plant, StrongPushIsDetectedAsAFall) {
  auto plant = makePlant();
  plant.addPush({0.2, 400, 0.2, 0, "chest"});
  const robot::JointVector s = robot::initialPosture();
  for (int k = 0; k < 1500 && !plant.fallen(); ++k) plant.step(s);
  EXPECT_TRUE(plant.fallen());
  EXPECT_GT(plant.fallTime(), 0.2);
}

TEST(PlantParams, ControlPeriodMustBeAMultipleOfThePhysicsStep) {
  auto c = stylewalk::io::Config::fromString("[plant]\ncontrol_dt = 0.0025\n");
  EXPECT_THROW(sim::PlantParams::fromConfig(c), stylewalk::io::InputError);
}

// The true CoM velocity is the derivative of the true CoM (each body's velocity taken at its own CoM), also while
// the robot swings its arms and is pushed.
TEST(Plant, TrueComVelocityIsTheDerivativeOfTheTrueCom) {
  auto plant = makePlant();
  plant.addPush({0.1, 150, 0.2, 30, "chest"});
  robot::JointVector s = robot::initialPosture();
  const int shoulder = 0;  // any joint: a moving limb is what separates a body's origin from its CoM
  double err_sq = 0, vel_sq = 0;
  int n = 0;
  Eigen::Vector3d com_prev = plant.truth().com, vel_prev = plant.truth().com_vel;
  const double dt = plant.params().control_dt;
  for (int k = 0; k < 400 && !plant.fallen(); ++k) {
    s[shoulder] = robot::initialPosture()[shoulder] + 0.3 * std::sin(8.0 * k * dt);
    plant.step(s);
    const auto& t = plant.truth();
    const Eigen::Vector3d fd = (t.com - com_prev) / dt, mid = 0.5 * (t.com_vel + vel_prev);
    err_sq += (fd - mid).squaredNorm(), vel_sq += mid.squaredNorm(), ++n;
    com_prev = t.com, vel_prev = t.com_vel;
  }
  ASSERT_GT(n, 300);
  EXPECT_LT(std::sqrt(err_sq / n), 0.02 * std::sqrt(vel_sq / n));  // within 2 % of the motion's RMS
}

// A plant that differs from the controller's model: heavier torso, other friction, shorter feet; the nominal
// model given to it is not touched.
TEST(Plant, MismatchChangesThePlantsModelOnly) {
  const robot::MjModelPtr nominal = robot::loadModel(robot::defaultModelPath());
  sim::PlantParams p;
  p.noise = sim::NoiseParams::none();
  EXPECT_EQ(sim::plantModel(nominal, p).get(), nominal.get());  // no mismatch: the same model
  p.mismatch.torso_mass_scale = 1.1;
  p.mismatch.friction = 0.5;
  p.mismatch.foot_length_scale = 0.9;
  const sim::Plant plant(nominal, p);
  const mjModel& m = *plant.model();
  ASSERT_NE(&m, nominal.get());
  const int chest = mj_name2id(&m, mjOBJ_BODY, "chest"), foot = mj_name2id(&m, mjOBJ_GEOM, "l_foot");
  const int ground = mj_name2id(&m, mjOBJ_GEOM, "ground");
  EXPECT_NEAR(m.body_mass[chest], 1.1 * nominal->body_mass[chest], 1e-12);
  EXPECT_NEAR(m.body_subtreemass[0], nominal->body_subtreemass[0] + 0.1 * (nominal->body_subtreemass[0] - [&] {
    double rest = 0;  // every body but the three scaled
    for (int b = 1; b < m.nbody; ++b) {
      const std::string name = mj_id2name(&m, mjOBJ_BODY, b);
      if (name != "torso_1" && name != "torso_2" && name != "chest") rest += nominal->body_mass[b];
    }
    return rest;
  }()), 1e-9);
  EXPECT_NEAR(m.geom_size[3 * foot], 0.9 * nominal->geom_size[3 * foot], 1e-12);
  EXPECT_DOUBLE_EQ(m.geom_friction[3 * foot], 0.5);
  EXPECT_DOUBLE_EQ(m.geom_friction[3 * ground], 0.5);
  EXPECT_DOUBLE_EQ(nominal->geom_friction[3 * foot], 1.0);  // the controller's model is unchanged
  EXPECT_NEAR(robot::RobotModel(plant.model()).soleHalfSize().x(), 0.9 * 0.118125, 1e-12);
  // it stands on the shorter feet: the weight on the soles is the heavier robot's
  sim::Plant standing(nominal, p);
  for (int k = 0; k < 500; ++k) standing.step(robot::initialPosture());
  EXPECT_FALSE(standing.fallen());
  const double fz = standing.truth().l_contact_force.z() + standing.truth().r_contact_force.z();
  EXPECT_NEAR(fz, m.body_subtreemass[0] * 9.81, 0.05 * fz);
}
