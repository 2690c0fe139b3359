#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "MannTestModel.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/math/SO3.hpp"

namespace gen = stylewalk::generation;
namespace robot = stylewalk::robot;
namespace io = stylewalk::io;
namespace test = stylewalk::test;

namespace {

const robot::MjModelPtr& model() {
  static const auto m = robot::loadModel(robot::defaultModelPath());
  return m;
}

Eigen::Isometry3d standingBase() {
  robot::RobotModel kin(model());
  return robot::standingBasePose(kin, robot::initialPosture());
}

gen::MannGeneratorParams params(double gamma = 0.6, double eta = 3) {
  gen::MannGeneratorParams p;
  p.spatial_scaling = gamma;
  p.time_scaling = eta;
  // the test networks lift and land their feet in place: every swing is a step, scaled as in eq. scaling
  p.min_step_length = p.min_step_yaw = p.min_swing_time = 0;
  p.footstep_scaling = gen::MannGeneratorParams::FootstepScaling::PerFoot;
  return p;
}

}  // namespace

TEST(MannAutoregression, RejectsAModelOfAnotherLayout) {
  auto w = test::testMannWeights();
  w.input_names.assign(gen::kInputSize, "x");
  EXPECT_THROW(gen::MannAutoregression(w, model(), {}), io::InputError);
  auto small = test::testMannWeights();
  small.x_mean.conservativeResize(100);
  EXPECT_THROW(gen::MannAutoregression(small, model(), {}), io::InputError);
}

// A style-conditioned model walks the style asked for: its style inputs are that style's one-hot vector; a style
// it lacks is an error that lists the ones it has. A model of one style walks "normal" only.
TEST(MannAutoregression, StyleInputsAreTheStyleAskedFor) {
  test::TestModelOptions o;
  o.styles = {"normal", "elderly", "active"};
  gen::MannAutoregression net(test::testMannWeights(o), model(), {});
  ASSERT_EQ(net.styles(), o.styles);
  net.setStyleWeights(net.styleWeights("elderly"));
  auto x = net.initialState(robot::initialPosture(), standingBase());
  net.step(x, gen::desiredTrajectory({}, gen::joystickPreset("forward")));
  EXPECT_EQ(net.lastInput().size(), gen::kInputSize + 3);
  EXPECT_EQ(net.lastInput().tail(3), Eigen::Vector3f(0, 1, 0));
  try {
    net.styleWeights("bouncy");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("normal, elderly, active"), std::string::npos) << e.what();
  }
  gen::MannAutoregression plain(test::testMannWeights(), model(), {});
  EXPECT_TRUE(plain.styles().empty());
  EXPECT_EQ(plain.styleWeights("normal").size(), 0);
  EXPECT_THROW(plain.styleWeights("elderly"), io::InputError);
  auto p = params(1.0);
  p.style = "youthful";
  EXPECT_THROW(gen::MannTrajectoryGenerator(test::testMannWeights(o), model(), p), io::InputError);
}

TEST(MannAutoregression, RejectsAnInferenceThreadCountOutOfRange) {
  for (const char* bad : {"0", "9"}) {
    auto c = io::Config::fromString(std::string("[generation]\ninference_threads = ") + bad + "\n");
    EXPECT_THROW(gen::AutoregressionParams::fromConfig(c), io::InputError) << bad;
  }
  auto c = io::Config::fromString("[generation]\ninference_threads = 2\n");
  EXPECT_EQ(gen::AutoregressionParams::fromConfig(c).inference_threads, 2);
}

TEST(MannAutoregression, StandingStartHasTheSupportCornerOnTheGround) {
  gen::MannAutoregression net(test::testMannWeights(), model(), {});
  const auto x = net.initialState(robot::initialPosture(), standingBase());
  EXPECT_NEAR(std::min(x.posture.lowest_corner[0], x.posture.lowest_corner[1]), 0.0, 1e-12);
  EXPECT_NEAR(x.posture.lowest_corner[0], 0.0, 2e-3);  // both soles flat
  EXPECT_NEAR(x.posture.lowest_corner[1], 0.0, 2e-3);
  EXPECT_NEAR(x.facing.x(), 1.0, 1e-3);
  EXPECT_NEAR(x.posture.com.z(), 0.7176, 2e-3);  // README: initial CoM 0.7176 m above the soles
}

TEST(MannAutoregression, SupportCornerStaysPutAndJointsAreFedBack) {
  gen::MannAutoregression net(test::testMannWeights(), model(), {});
  auto x = net.initialState(robot::initialPosture(), standingBase());
  const auto d = gen::desiredTrajectory({}, gen::joystickPreset("forward"));
  for (int k = 0; k < 60; ++k) {
    const int foot = x.support_foot, corner = x.support_corner;
    const Eigen::Vector2d anchor = x.anchor;
    net.step(x, d);
    EXPECT_NEAR(std::min(x.posture.lowest_corner[0], x.posture.lowest_corner[1]), 0.0, 1e-9);
    if (x.support_foot == foot && x.support_corner == corner) {
      EXPECT_EQ(x.anchor, anchor);  // no slide
    }
    // the corner's world position by a fresh forward kinematics of the new state
    robot::RobotModel kin(model());
    kin.setState(x.posture.base_position, x.posture.base_orientation, x.posture.s);
    const double c[4][2] = {{0.08, 0.03}, {0.08, -0.03}, {-0.08, 0.03}, {-0.08, -0.03}};
    const auto sole = kin.framePose(kin.frame(x.support_foot == 0 ? "l_sole" : "r_sole"));
    const Eigen::Vector3d w = sole * Eigen::Vector3d(c[x.support_corner][0], c[x.support_corner][1], 0);
    EXPECT_NEAR((w.head<2>() - x.anchor).norm(), 0.0, 1e-9);
    EXPECT_NEAR(w.z(), 0.0, 1e-9);
    EXPECT_TRUE((x.posture.s.array() >= kin.jointLower().array()).all());
    EXPECT_TRUE((x.posture.s.array() <= kin.jointUpper().array()).all());
  }
}

TEST(MannAutoregression, WithTheSupportFootYawTheSupportSoleDoesNotTurn) {
  gen::AutoregressionParams p;
  p.base_yaw = gen::BaseYaw::SupportFoot;
  gen::MannAutoregression net(test::testMannWeights(), model(), p);
  auto x = net.initialState(robot::initialPosture(), standingBase());
  const auto d = gen::desiredTrajectory({}, gen::joystickPreset("left"));
  const auto yaw = [](const Eigen::Isometry3d& H) { return stylewalk::math::yawOf(H.linear()); };
  int held = 0;
  for (int k = 0; k < 60; ++k) {
    const int foot = x.support_foot;
    const double before = yaw(x.posture.sole[foot]);
    net.step(x, d);
    if (x.support_foot != foot) continue;
    EXPECT_NEAR(yaw(x.posture.sole[foot]), before, 1e-9) << k;
    EXPECT_NEAR(yaw(x.posture.sole[foot]), x.anchor_yaw, 1e-9) << k;
    ++held;
  }
  EXPECT_GT(held, 30);
}

TEST(MannAutoregression, BaseYawKey) {
  auto c = stylewalk::io::Config::fromString("[generation]\nbase_yaw = \"support_foot\"\n", "test");
  EXPECT_EQ(gen::AutoregressionParams::fromConfig(c).base_yaw, gen::BaseYaw::SupportFoot);
  auto d = stylewalk::io::Config::fromString("[generation]\nbase_yaw = \"predicted\"\n", "test");
  EXPECT_EQ(gen::AutoregressionParams::fromConfig(d).base_yaw, gen::BaseYaw::Predicted);
  EXPECT_EQ(gen::AutoregressionParams{}.base_yaw, gen::BaseYaw::Predicted);
  auto bad = stylewalk::io::Config::fromString("[generation]\nbase_yaw = \"sideways\"\n", "test");
  EXPECT_THROW(gen::AutoregressionParams::fromConfig(bad), stylewalk::io::InputError);
}

TEST(MannAutoregression, InputBlendsThePredictedFutureIntoTheDesiredOne) {
  gen::MannAutoregression net(test::testMannWeights(), model(), {});
  auto x = net.initialState(robot::initialPosture(), standingBase());
  const auto d = gen::desiredTrajectory({}, gen::joystickPreset("left"));
  for (int k = 0; k < 20; ++k) net.step(x, d);
  const auto before = x;  // the previous prediction, the past window, the joints
  net.step(x, d);
  const Eigen::VectorXf& in = net.lastInput();
  const auto at = [&](int i) { return Eigen::Vector2d(in[i], in[i + 1]); };
  const Eigen::Matrix2d R = gen::toFacingFrame(before.facing);
  for (int i = 0; i < gen::kFuturePoints; ++i) {
    const double a = (i + 1.0) / 6, tp = std::pow(a, 1.5), td = std::pow(a, 1.3);
    const int c = 2 * (gen::kPastPoints + i);
    EXPECT_NEAR((at(c) - ((1 - tp) * before.future_position[i] + tp * d.position[i])).norm(), 0, 1e-6);
    EXPECT_NEAR((at(gen::kInVelocity + c) - ((1 - td) * before.future_velocity[i] + td * d.velocity[i])).norm(), 0, 1e-6);
    const Eigen::Vector2d f = ((1 - td) * before.future_facing[i] + td * d.facing[i]).normalized();
    EXPECT_NEAR((at(gen::kInFacing + c) - f).norm(), 0, 1e-6);
  }
  // the past: every 10th of the 51 samples, the present last, in the facing frame at the base
  for (int i = 0; i < gen::kPastPoints; ++i) {
    const int k = (before.head + 10 * i) % gen::kPastSamples;
    const Eigen::Vector2d p = R * (before.past_position[k] - before.posture.base_position.head<2>());
    EXPECT_NEAR((at(2 * i) - p).norm(), 0, 1e-6);
    EXPECT_NEAR((at(gen::kInFacing + 2 * i) - R * before.past_facing[k]).norm(), 0, 1e-6);
  }
  EXPECT_NEAR((at(2 * (gen::kPastPoints - 1))).norm(), 0, 1e-6);  // the present is the origin
  EXPECT_NEAR((at(gen::kInFacing + 2 * (gen::kPastPoints - 1)) - Eigen::Vector2d::UnitX()).norm(), 0, 1e-6);
  // the joints fed back
  for (int j = 0; j < robot::kJoints; ++j) {
    EXPECT_FLOAT_EQ(in[gen::kInJoints + j], float(before.posture.s[j]));
    EXPECT_FLOAT_EQ(in[gen::kInJoints + robot::kJoints + j], float(before.posture.ds[j]));
  }
}

TEST(MannAutoregression, YawIntegratesThePredictedRateUnlessStopped) {
  test::TestModelOptions o;
  o.yaw_rate = 0.5;
  o.joint_std = 0;  // constant joints: the posture, hence the base, does not move
  o.base_std = 1e-6f;
  gen::AutoregressionParams never_stopped;
  never_stopped.stopped_tolerance = 0;
  gen::MannAutoregression net(test::testMannWeights(o), model(), never_stopped);
  auto x = net.initialState(robot::initialPosture(), standingBase());
  const auto yaw = [](const gen::AutoregressiveState& s) {
    return stylewalk::math::yawOf(s.posture.base_orientation.toRotationMatrix());
  };
  const double yaw0 = yaw(x);
  const auto d = gen::desiredTrajectory({}, gen::joystickPreset("left"));
  for (int k = 0; k < 50; ++k) net.step(x, d);
  EXPECT_NEAR(yaw(x) - yaw0, 50 * 0.02 * 0.5, 1e-5);
  // the oldest of the 51 past samples is 50 steps (1 s) old: the robot faced 0.5 rad to the right of now
  const Eigen::Vector2d past = gen::toFacingFrame(x.facing) * x.past_facing[x.head];
  EXPECT_NEAR(std::atan2(past.y(), past.x()), -0.5, 1e-5);

  // with the authors' tolerance the unchanged input means "stopped": no more turning
  gen::MannAutoregression authors(test::testMannWeights(o), model(), {});
  auto y = authors.initialState(robot::initialPosture(), standingBase());
  for (int k = 0; k < 50; ++k) authors.step(y, d);
  EXPECT_TRUE(y.stopped);
  EXPECT_LT(yaw(y) - yaw0, 0.1);
}

TEST(MannGenerator, KnotsScalingAndContactsAreConsistent) {
  gen::MannTrajectoryGenerator g1(test::testMannWeights(), model(), params(1.0, 3));
  gen::MannTrajectoryGenerator g6(test::testMannWeights(), model(), params(0.6, 2));
  gen::GeneratedTrajectory a, b;
  const auto in = gen::joystickPreset("forward");
  g1.generate(g1.initialState(robot::initialPosture(), standingBase()), in, a);
  g6.generate(g6.initialState(robot::initialPosture(), standingBase()), in, b);
  ASSERT_EQ(a.knots.size(), size_t(g1.params().steps() + 1));
  ASSERT_EQ(a.knots.size(), 41u);  // 2.4 s at eta 3: 40 steps of 60 ms
  ASSERT_EQ(b.knots.size(), 61u);  // at eta 2: 60 steps of 40 ms
  for (size_t k = 0; k < a.knots.size(); ++k) {
    EXPECT_NEAR(a.knots[k].t, 0.06 * double(k), 1e-9);
    // the same network steps, scaled: eq. scaling
    EXPECT_NEAR((b.knots[k].com - b.knots[0].com - 0.6 * (a.knots[k].com - a.knots[0].com)).norm(), 0, 1e-9);
    EXPECT_NEAR((b.knots[k].base_position - b.knots[0].base_position -
                 0.6 * (a.knots[k].base_position - a.knots[0].base_position)).norm(), 0, 1e-9);
    EXPECT_NEAR((b.knots[k].com_velocity - a.knots[k].com_velocity * 0.6 * 3 / 2).norm(), 0, 1e-9);
    EXPECT_NEAR((b.knots[k].angular_momentum - a.knots[k].angular_momentum * 3 / 2).norm(), 0, 1e-9);
  }
  for (const auto* t : {&a, &b}) {
    for (int f = 0; f < 2; ++f) {
      const auto& steps = t->feet[f].steps;
      for (size_t i = 0; i < steps.size(); ++i) {
        EXPECT_LT(steps[i].t_on, steps[i].t_off);
        EXPECT_EQ(steps[i].position.z(), 0.0);
        if (i > 0) {
          EXPECT_LE(steps[i - 1].t_off, steps[i].t_on);
        }
      }
      for (const auto& k : t->knots) EXPECT_EQ(k.contact[f], t->feet[f].activeAt(k.t + 1e-9) >= 0) << k.t;
    }
  }
}

TEST(MannGenerator, ContactFootstepsAreScaledFromTheSameFoot) {
  // swinging knees: the feet lift and land in turn within the horizon
  gen::MannTrajectoryGenerator g1(test::oscillatorMannWeights(), model(), params(1.0, 1));
  gen::MannTrajectoryGenerator g5(test::oscillatorMannWeights(), model(), params(0.5, 1));
  gen::GeneratedTrajectory a, b;
  g1.generate(g1.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), a);
  g5.generate(g5.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), b);
  int landings = 0;
  for (int f = 0; f < 2; ++f) {
    ASSERT_EQ(a.feet[f].steps.size(), b.feet[f].steps.size());
    for (size_t i = 1; i < a.feet[f].steps.size(); ++i, ++landings) {
      const Eigen::Vector3d na = a.feet[f].steps[i].position - a.feet[f].steps[i - 1].position;
      const Eigen::Vector3d nb = b.feet[f].steps[i].position - b.feet[f].steps[i - 1].position;
      EXPECT_NEAR((nb - 0.5 * na).norm(), 0, 1e-9);
      EXPECT_EQ(a.feet[f].steps[i].t_on, b.feet[f].steps[i].t_on);
    }
  }
  EXPECT_GE(landings, 4);  // 2.4 s of a 1 s swing
  // contacts alternate: a foot lands while the other one stands
  for (int f = 0; f < 2; ++f) {
    for (size_t i = 1; i < a.feet[f].steps.size(); ++i) EXPECT_GE(a.feet[1 - f].activeAt(a.feet[f].steps[i].t_on), 0);
  }
}

// generation.min_step_width: every landing at least that far sideways from the other foot's contact, in the
// feet's mean heading; landings already wider keep their place.
TEST(MannGenerator, LandingsKeepTheMinimumStepWidth) {
  auto p = params(1.0, 1);
  p.footstep_scaling = gen::MannGeneratorParams::FootstepScaling::Relative;
  gen::MannTrajectoryGenerator free(test::oscillatorMannWeights(), model(), p);
  p.min_step_width = 0.3;  // wider than the standing feet (0.18 m)
  gen::MannTrajectoryGenerator wide(test::oscillatorMannWeights(), model(), p);
  gen::GeneratedTrajectory a, b;
  free.generate(free.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), a);
  wide.generate(wide.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), b);
  int landings = 0;
  for (int f = 0; f < 2; ++f) {
    ASSERT_EQ(a.feet[f].steps.size(), b.feet[f].steps.size());
    for (size_t i = 1; i < b.feet[f].steps.size(); ++i, ++landings) {
      const auto& step = b.feet[f].steps[i];
      const int other = b.feet[1 - f].activeAt(step.t_on);
      ASSERT_GE(other, 0);
      const auto& o = b.feet[1 - f].steps[static_cast<size_t>(other)];
      const Eigen::Matrix3d R = stylewalk::math::rotZ(stylewalk::math::meanAngle(o.yaw, step.yaw));
      const double side = (R.transpose() * (step.position - o.position)).y() * (f == 0 ? 1 : -1);
      EXPECT_GE(side, 0.3 - 1e-9) << "foot " << f << " step " << i;
      EXPECT_LT(std::abs(a.feet[f].steps[i].t_on - step.t_on), 1e-12);  // the timing is the network's
    }
  }
  EXPECT_GE(landings, 4);
  // a minimum below the network's width changes nothing
  p.min_step_width = 0.05;
  gen::MannTrajectoryGenerator narrow(test::oscillatorMannWeights(), model(), p);
  gen::GeneratedTrajectory c;
  narrow.generate(narrow.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), c);
  for (int f = 0; f < 2; ++f)
    for (size_t i = 0; i < c.feet[f].steps.size(); ++i)
      EXPECT_LT((c.feet[f].steps[i].position - a.feet[f].steps[i].position).norm(), 1e-12);
}

TEST(MannGenerator, SwingsThatLandInPlaceAreNoStep) {
  // the oscillator lifts and lands its feet in place: with a 0.5 m minimum step no swing is a step
  auto p = params(1.0, 1);
  gen::MannTrajectoryGenerator every(test::oscillatorMannWeights(), model(), p);
  p.min_step_length = 0.5, p.min_step_yaw = 1.0;
  gen::MannTrajectoryGenerator none(test::oscillatorMannWeights(), model(), p);
  gen::GeneratedTrajectory a, b;
  every.generate(every.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), a);
  none.generate(none.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), b);
  ASSERT_GE(a.feet[0].steps.size() + a.feet[1].steps.size(), 6u);  // 2 initial contacts + >= 4 landings
  for (int f = 0; f < 2; ++f) {
    // the last swing may still be in the air at the horizon's end; every landed one was undone
    ASSERT_EQ(b.feet[f].steps.size(), 1u) << f;
    const double lifted = b.feet[f].steps[0].t_off;
    for (const auto& k : b.knots)
      EXPECT_EQ(k.contact[f], k.t < lifted - 1e-9) << "foot " << f << " at " << k.t;  // the knots agree
  }
}

TEST(MannGenerator, RegenerationContinuesFromTheMergeIndex) {
  gen::MannTrajectoryGenerator g(test::testMannWeights(), model(), params());
  gen::MannPlanner planner(g, g.initialState(robot::initialPosture(), standingBase()));
  EXPECT_NEAR(planner.schedule().period, 0.3, 1e-12);  // T_MPC 50 ms, eta 3
  ASSERT_EQ(planner.schedule().merge_index, 5);
  const auto first = planner.next(gen::joystickPreset("forward"));  // a copy
  const auto& second = planner.next(gen::joystickPreset("forward"));
  const auto& m = first.knots[5];
  EXPECT_NEAR(second.knots[0].t, 0.3, 1e-12);
  EXPECT_EQ(second.knots[0].com, m.com);
  EXPECT_EQ(second.knots[0].s, m.s);
  // the same joystick: the overlap is the same trajectory
  for (size_t k = 0; k + 5 < first.knots.size(); ++k) EXPECT_EQ(second.knots[k].base_position, first.knots[k + 5].base_position);
}

// Stopping, the knots of eta 3 with a stop speed-up of 2 are every second knot of eta 1.5: the same network
// steps, twice as many per knot, their velocities scaled by the rate. A robot standing has no stop to speed up,
// and a walking command ends it: the knots are eta 3's again.
TEST(MannGenerator, AStopRunsStopSpeedupNetworkStepsPerKnot) {
  auto fast = params(0.6, 3), eta15 = params(0.6, 1.5), eta3 = params(0.6, 3);
  fast.stop_speedup = 2;
  fast.stop_speed = 100;  // m/s: from the first knot of a stop
  eta15.stop_speedup = eta3.stop_speedup = 1;
  gen::MannTrajectoryGenerator g2(test::oscillatorMannWeights(), model(), fast);  // it lifts and lands its feet
  gen::MannTrajectoryGenerator g15(test::oscillatorMannWeights(), model(), eta15);
  gen::MannTrajectoryGenerator g3(test::oscillatorMannWeights(), model(), eta3);
  gen::GeneratedTrajectory walk, a, b;
  g3.generate(g3.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), walk);
  size_t j = 1;
  while (j < walk.states.size() && walk.states[j].inContact(0) && walk.states[j].inContact(1)) ++j;
  ASSERT_LT(j, walk.states.size()) << "a foot in the air";
  const auto stop = gen::joystickPreset("stop");
  g2.generate(walk.states[j], stop, a);
  g15.generate(walk.states[j], stop, b);
  ASSERT_EQ(a.knots.size(), 41u);
  ASSERT_EQ(b.knots.size(), 81u);
  size_t fast_knots = 0;
  for (size_t k = 1; k < a.knots.size() && a.states[k].stopping; ++k, ++fast_knots) {  // until it stands
    const auto &x = a.knots[k], &y = b.knots[2 * k];
    EXPECT_NEAR(x.t - a.knots[0].t, 0.06 * double(k), 1e-9);
    EXPECT_NEAR(x.t, y.t, 1e-9);
    EXPECT_NEAR((x.com - y.com).norm(), 0, 1e-9);
    EXPECT_NEAR((x.com_velocity - y.com_velocity).norm(), 0, 1e-9);
    EXPECT_NEAR((x.angular_momentum - y.angular_momentum).norm(), 0, 1e-9);
    EXPECT_EQ(x.s, y.s);
  }
  EXPECT_EQ(fast_knots, 40u);  // the oscillator never stands
  gen::MannTrajectoryGenerator still(test::testMannWeights(), model(), fast);  // standing from the start
  gen::GeneratedTrajectory e;
  still.generate(still.initialState(robot::initialPosture(), standingBase()), stop, e);
  for (const auto& x : e.states) EXPECT_FALSE(x.stopping) << "standing: no stop to speed up";
  gen::GeneratedTrajectory c, d;
  const auto forward = gen::joystickPreset("forward");
  g2.generate(a.states.back(), forward, c);
  g3.generate(a.states.back(), forward, d);
  for (size_t k = 1; k < c.knots.size(); ++k) {
    EXPECT_FALSE(c.states[k].stopping);
    EXPECT_EQ(c.knots[k].com, d.knots[k].com);
  }
}

// The generation in its own thread, with its inferences split over two threads, against one thread in lockstep.
TEST(MannGenerator, ThreadedGenerationEqualsLockstep) {
  gen::MannTrajectoryGenerator lockstep(test::testMannWeights(), model(), params());
  gen::MannPlanner planner(lockstep, lockstep.initialState(robot::initialPosture(), standingBase()));
  auto threaded = params();
  threaded.autoregression.inference_threads = 2;
  gen::AsyncMannGenerator async(test::testMannWeights(), model(), threaded);
  auto x = async.generator().initialState(robot::initialPosture(), standingBase());
  const char* inputs[] = {"forward", "left", "left", "stop"};
  for (const char* name : inputs) {
    const auto in = gen::joystickPreset(name);
    async.request(x, in);
    const auto& expected = planner.next(in);
    const auto& got = async.result();
    ASSERT_EQ(got.knots.size(), expected.knots.size());
    for (size_t k = 0; k < got.knots.size(); ++k) {
      EXPECT_EQ(got.knots[k].base_position, expected.knots[k].base_position);
      EXPECT_EQ(got.knots[k].s, expected.knots[k].s);
      EXPECT_EQ(got.knots[k].angular_momentum, expected.knots[k].angular_momentum);
    }
    x = got.states[5];
  }
}

TEST(MannGenerator, PlanIsResampledAtTheMpcPeriod) {
  gen::MannTrajectoryGenerator g(test::testMannWeights(), model(), params());
  gen::GeneratedTrajectory t;
  g.generate(g.initialState(robot::initialPosture(), standingBase(), 1.5), gen::joystickPreset("forward"), t);
  const auto p = gen::toPlan(t, 0.05);
  EXPECT_EQ(p.centroidal.t0, 1.5);
  EXPECT_EQ(p.centroidal.dt, 0.05);
  ASSERT_EQ(p.centroidal.samples.size(), 49u);  // 2.4 s / 50 ms + 1
  ASSERT_EQ(p.postures.samples.size(), 49u);
  EXPECT_EQ(p.postures.t0, 1.5);
  EXPECT_EQ(p.postures.dt, 0.05);
  EXPECT_NEAR((p.centroidal.samples[0].com - t.knots[0].com).norm(), 0, 1e-12);
  // 0.15 s = knot 2.5: the mean of knots 2 and 3 (first order)
  EXPECT_NEAR((p.centroidal.samples[3].com - 0.5 * (t.knots[2].com + t.knots[3].com)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.centroidal.samples.back().com - t.knots.back().com).norm(), 0, 1e-12);
  for (int f = 0; f < 2; ++f) EXPECT_EQ(p.feet[f].steps.size(), t.feet[f].steps.size());
  EXPECT_EQ(p.posture, t.knots[0].s);
}

TEST(MannGenerator, PlanCarriesTheGeneratedContactsInRobotTime) {
  gen::MannTrajectoryGenerator g(test::oscillatorMannWeights(), model(), params(0.6, 3));
  gen::GeneratedTrajectory t;
  g.generate(g.initialState(test::swingingPosture(), standingBase()), gen::joystickPreset("forward"), t);
  const auto p = gen::toPlan(t, 0.05);
  int swings = 0;
  for (int f = 0; f < 2; ++f) {
    const auto& steps = p.feet[f].steps;
    ASSERT_GE(steps.size(), 2u);
    EXPECT_EQ(steps.front().t_on, -std::numeric_limits<double>::infinity());  // standing at the start
    for (size_t i = 1; i < steps.size(); ++i, ++swings) {
      const double swing = steps[i].t_on - steps[i - 1].t_off;  // robot time: eta x the network's
      EXPECT_GT(swing, 3 * 0.04 - 1e-9);                         // at least the two trigger delays
      EXPECT_EQ(p.feet[f].activeAt(0.5 * (steps[i].t_on + steps[i - 1].t_off)), -1);
      EXPECT_EQ(p.feet[f].nextAfter(steps[i - 1].t_off + 1e-6), int(i));
    }
  }
  EXPECT_GE(swings, 2);
}
