#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>

#include "MocapTestData.hpp"
#include "stylewalk/mocap/CommandReference.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/mocap/Features.hpp"
#include "stylewalk/robot/MujocoModel.hpp"

namespace mocap = stylewalk::mocap;
namespace robot = stylewalk::robot;
namespace io = stylewalk::io;
namespace mt = stylewalk::mocap::test;

namespace {

robot::MjModelPtr model() {
  static const auto m = robot::loadModel(robot::defaultModelPath());
  return m;
}

const Eigen::Matrix3d kReflect = Eigen::Vector3d(1, -1, 1).asDiagonal();

// Walking straight along a heading at constant speed, joints still.
mocap::RobotMotion straight(double heading, double speed, int frames) {
  mocap::RobotMotion m;
  m.rate = mocap::kFeatureRate;
  const Eigen::Vector3d dir(std::cos(heading), std::sin(heading), 0);
  for (int k = 0; k < frames; ++k) {
    m.base_position.push_back(Eigen::Vector3d(1, 2, 0.7) + speed * k / m.rate * dir);
    m.base_orientation.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ())));
    m.joints.push_back(robot::JointVector::Zero());
    m.contact.push_back(0);
  }
  return m;
}

}  // namespace

TEST(Features, SizesAndNamesAreTheMannLayout) {
  EXPECT_EQ(mocap::kInputSize, 124);
  EXPECT_EQ(mocap::kOutputSize, 91);
  const auto in = mocap::inputNames(), out = mocap::outputNames();
  ASSERT_EQ(in.size(), 124u);
  ASSERT_EQ(out.size(), 91u);
  EXPECT_EQ(in[0], "base_pos_x_0");
  EXPECT_EQ(in[1], "base_pos_y_0");
  EXPECT_EQ(in[24], "facing_x_0");
  EXPECT_EQ(in[48], "base_vel_x_0");
  EXPECT_EQ(in[72], "s_l_hip_pitch");
  EXPECT_EQ(in[98], "ds_l_hip_pitch");
  EXPECT_EQ(out[0], "base_pos_x_6");
  EXPECT_EQ(out[36], "s_l_hip_pitch");
  EXPECT_EQ(out[90], "base_yaw_rate");
}

// Straight walking at 0.5 m/s along any heading: in the facing frame the base points lie on the x axis at
// 0.2 s * 0.5 m/s per point, facing (1, 0), velocity (0.5, 0); the output base velocity is (0.5, 0, 0).
TEST(Features, StraightWalkInTheFacingFrame) {
  robot::RobotModel rm(model());
  for (double heading : {0.0, 1.0, -2.5}) {
    const auto m = straight(heading, 0.5, 200);
    io::FeatureMatrix X(0, mocap::kInputSize), Y(0, mocap::kOutputSize);
    mocap::appendFeatures(rm, m, X, Y);
    ASSERT_EQ(X.rows(), mocap::featureSamples(200));
    ASSERT_EQ(X.rows(), 200 - 111);
    for (int r = 0; r < X.rows(); r += 17) {
      for (int i = 0; i < mocap::kPoints; ++i) {
        EXPECT_NEAR(X(r, 2 * i), 0.5 * 0.2 * (i - 5), 1e-5);
        EXPECT_NEAR(X(r, 2 * i + 1), 0.0, 1e-5);
        EXPECT_NEAR(X(r, 24 + 2 * i), 1.0, 1e-5);
        EXPECT_NEAR(X(r, 48 + 2 * i), 0.5, 1e-5);
      }
      EXPECT_NEAR(Y(r, 0), 0.5 * 0.2, 1e-5);  // first future point of t+1
      EXPECT_NEAR(Y(r, 88), 0.5, 1e-5);
      EXPECT_NEAR(Y(r, 89), 0.0, 1e-5);
      EXPECT_NEAR(Y(r, 90), 0.0, 1e-5);
    }
  }
}

// Outputs at t are the inputs' quantities at t+1 (the network predicts the next step).
TEST(Features, OutputJointsAreTheNextFrame) {
  robot::RobotModel rm(model());
  auto m = straight(0.3, 0.4, 150);
  for (int k = 0; k < m.size(); ++k) m.joints[k][3] = -0.01 * k;  // l_knee ramps
  io::FeatureMatrix X(0, mocap::kInputSize), Y(0, mocap::kOutputSize);
  mocap::appendFeatures(rm, m, X, Y);
  for (int r = 0; r + 1 < X.rows(); ++r) {
    EXPECT_FLOAT_EQ(Y(r, 36 + 3), X(r + 1, 72 + 3));
    EXPECT_NEAR(X(r, 98 + 3), -0.01 * mocap::kFeatureRate, 1e-4);
  }
}

TEST(Motion, TargetsResampledTo50HzKeepDurationAndInterpolate) {
  std::vector<mocap::LinkTargets> t(31);
  for (size_t k = 0; k < t.size(); ++k)
    for (auto& R : t[k].R) R = Eigen::AngleAxisd(0.01 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto r = mocap::resample(t, 30, 50);
  ASSERT_EQ(r.size(), 51u);  // 1 s at 30 Hz -> 1 s at 50 Hz
  for (size_t k = 0; k < r.size(); ++k)
    EXPECT_NEAR(Eigen::AngleAxisd(r[k].R[3]).angle(), 0.01 * (k * 30.0 / 50.0), 1e-9);  // source frame k*30/50
}

// A straight walk played backwards walks backwards: the same facing, the base velocity and the future base
// points negated, the poses in the opposite order.
TEST(Motion, TimeReversedWalkWalksBackwards) {
  robot::RobotModel rm(model());
  const auto m = straight(0.3, 0.5, 200);
  const auto r = mocap::timeReversed(m);
  ASSERT_EQ(r.size(), m.size());
  EXPECT_LT((r.base_position.front() - m.base_position.back()).norm(), 1e-12);
  io::FeatureMatrix X(0, mocap::kInputSize), Y(0, mocap::kOutputSize), Xr = X, Yr = Y;
  mocap::appendFeatures(rm, m, X, Y);
  mocap::appendFeatures(rm, r, Xr, Yr);
  ASSERT_EQ(X.rows(), Xr.rows());
  const int ahead = 2 * (mocap::kPastPoints + 4);  // x of the point 1 s ahead
  EXPECT_NEAR(X(0, ahead), 0.5, 1e-3);
  EXPECT_NEAR(Xr(0, ahead), -0.5, 1e-3);
  EXPECT_NEAR(Xr(0, 2 * mocap::kPoints), 1.0, 1e-6);  // facing x: unchanged
  EXPECT_NEAR(Yr(0, 88), -0.5, 1e-3);                  // base_vx
}

// Mirroring is a reflection of the whole body through the world x-z plane: every link of the mirrored motion
// is the reflection of its partner link (forward kinematics of the model).
TEST(Motion, MirrorReflectsEveryLinkOntoItsPartner) {
  robot::RobotModel rm(model());
  const mocap::Mirror mirror(rm);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  mocap::RobotMotion m;
  m.rate = 50;
  robot::JointVector s;
  for (int j = 0; j < robot::kJoints; ++j) s[j] = rm.jointLower()[j] + u(rng) * (rm.jointUpper()[j] - rm.jointLower()[j]);
  m.joints = {s};
  m.contact = {1};  // left foot, front right corner -> right foot, front left corner
  m.base_position = {Eigen::Vector3d(0.3, 0.4, 0.8)};
  m.base_orientation = {Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 1).normalized()))};
  const auto mm = mirror(m);
  const auto partner = [](std::string n) {
    if (n.rfind("l_", 0) == 0) n[0] = 'r';
    else if (n.rfind("r_", 0) == 0) n[0] = 'l';
    return n;
  };
  std::vector<Eigen::Isometry3d> a, b;
  const std::vector<std::string> links = {"l_sole", "r_sole", "l_forearm", "r_upper_arm", "head", "chest", "l_lower_leg"};
  rm.setState(m.base_position[0], m.base_orientation[0], m.joints[0]);
  for (const auto& l : links) a.push_back(rm.framePose(rm.frame(l)));
  rm.setState(mm.base_position[0], mm.base_orientation[0], mm.joints[0]);
  for (const auto& l : links) b.push_back(rm.framePose(rm.frame(partner(l))));
  for (size_t i = 0; i < links.size(); ++i) {
    EXPECT_LT((kReflect * a[i].translation() - b[i].translation()).norm(), 1e-5) << links[i];  // the MJCF right leg is symmetric to ~1e-6
    // reflected frame: M R M (axes reflected, then the y axis flipped back to keep it right-handed)
    EXPECT_LT((kReflect * a[i].linear() * kReflect - b[i].linear()).norm(), 1e-5) << links[i];  // the MJCF right leg is symmetric to ~1e-6
  }
  EXPECT_EQ(mm.contact[0], 7);
  EXPECT_TRUE(mirror(mm).joints[0].isApprox(s, 1e-12));  // an involution
}

namespace {

mocap::RobotMotion retargetReal(mocap::Retargeter& r, const char* rel) {
  const auto bvh = mocap::readBvh(mocap::test::clip(rel));
  const auto map = mocap::findMapping(mocap::defaultMappingDir(), bvh.skeleton, bvh.file);
  const auto [first, count] = mocap::trimmedRange(bvh, map, bvh.file.stem().string());
  return mocap::retargetClip(r, bvh, map, first, count);
}

}  // namespace

// Must-show on real clips (one per skeleton): no joint-limit violation; the stance foot's contact vertex stays
// put, every step within 1 cm (a corner touching within 5 mm of the ground), also in Neutral_FW, which turns
// round on the spot four times with the human foot pivoting on the ground (the support foot's yaw is held:
// RetargetParams::stance_yaw_weight); no sole corner deeper than lift_height into the ground.
TEST(RealClips, JointLimitsAndStanceSlip) {
  REQUIRE_MOCAP();
  mocap::Retargeter r(model(), {});
  for (const char* rel : {mt::kStyleWalk, mt::kBandaiWalk}) {
    const auto m = retargetReal(r, rel);
    const auto q = mocap::assess(r, m, 0.005);
    EXPECT_EQ(q.joint_limit_violations, 0) << rel;
    ASSERT_GE(q.step_slip_m.size(), 10u) << rel;
    EXPECT_LE(q.max_stance_slip_m, 0.01) << rel;
    EXPECT_LE(q.max_penetration_m, r.params().lift_height + 1e-3) << rel;
    RecordProperty(std::string("max_stance_slip_m_") + (rel == mt::kStyleWalk ? "100style" : "bandai"),
                   std::to_string(q.max_stance_slip_m));
  }
}

// Must-show: the mirrored copy of a straight walk is its mirror image: every sole pose is the reflection of the
// other foot's, the ground features are the same with y negated, and the walk and its mirror drift sideways
// by opposite amounts (a straight walk: little of either).
TEST(RealClips, MirroredStraightWalkIsSymmetric) {
  REQUIRE_MOCAP();
  mocap::Retargeter r(model(), {});
  robot::RobotModel& rm = r.model();
  const mocap::Mirror mirror(rm);
  const auto m = retargetReal(r, mt::kBandaiWalk);  // net yaw 1 deg (clips.csv)
  const auto mm = mirror(m);
  for (int k = 0; k < m.size(); k += 7) {
    rm.setState(m.base_position[k], m.base_orientation[k], m.joints[k]);
    const auto right = rm.framePose(rm.frame("r_sole"));
    rm.setState(mm.base_position[k], mm.base_orientation[k], mm.joints[k]);
    const auto left = rm.framePose(rm.frame("l_sole"));
    EXPECT_LT((kReflect * right.translation() - left.translation()).norm(), 1e-5);
    EXPECT_LT((kReflect * right.linear() * kReflect - left.linear()).norm(), 1e-5);
  }
  io::FeatureMatrix X(0, mocap::kInputSize), Y(0, mocap::kOutputSize), Xm = X, Ym = Y;
  mocap::appendFeatures(rm, m, X, Y);
  mocap::appendFeatures(rm, mm, Xm, Ym);
  ASSERT_EQ(X.rows(), Xm.rows());
  ASSERT_GT(X.rows(), 100);
  for (int c = 0; c < 72; ++c) {  // ground features: x equal, y opposite
    const float sign = c % 2 ? -1.0f : 1.0f;
    EXPECT_LT((Xm.col(c) - sign * X.col(c)).cwiseAbs().maxCoeff(), 1e-4) << mocap::inputNames()[c];
  }
  double vy = 0, vym = 0;
  for (int r0 = 0; r0 < X.rows(); ++r0) vy += Y(r0, 89), vym += Ym(r0, 89);
  vy /= X.rows(), vym /= X.rows();
  EXPECT_NEAR(vy, -vym, 1e-5);
  EXPECT_LT(std::abs(vy), 0.05);  // m/s sideways on average, walking at ~0.9 m/s
}

TEST(CommandReference, MotionTypesFromClipNamesAndMirroring) {
  using stylewalk::mocap::clipMotionType;
  EXPECT_EQ(clipMotionType("bandai/dataset-2/dataset-2_walk-turn-left_normal_001", false), "turn_left");
  EXPECT_EQ(clipMotionType("bandai/dataset-2/dataset-2_walk-turn-left_normal_001", true), "turn_right");
  EXPECT_EQ(clipMotionType("bandai/dataset-2/dataset-2_walk-turn-right_normal_001", true), "turn_left");
  EXPECT_EQ(clipMotionType("bandai/dataset-1/dataset-1_walk-back_proud_001", true), "backward");
  EXPECT_EQ(clipMotionType("bandai/dataset-1/dataset-1_walk_normal_001", false), "forward");
  EXPECT_EQ(clipMotionType("100style/Neutral_FW", false), "forward");
  EXPECT_EQ(clipMotionType("100style/Neutral_FW_reversed", true), "backward");
  EXPECT_EQ(clipMotionType("100style/Neutral_ID_reversed", false), "");
  EXPECT_EQ(clipMotionType("100style/Neutral_TR1", false), "");
  EXPECT_EQ(clipMotionType("bandai/dataset-1/dataset-1_walk-left_normal_001", false), "");
}

TEST(CommandReference, MediansOfTheNextSecondPerTypeAndScaled) {
  namespace mocap = stylewalk::mocap;
  stylewalk::io::Dataset d;
  d.X = stylewalk::io::FeatureMatrix::Zero(6, mocap::kInputSize);
  d.Y = stylewalk::io::FeatureMatrix::Zero(6, mocap::kOutputSize);
  d.clips = {{"x/dataset-1_walk_normal_001", "normal", 0, 3, false, false},
             {"x/dataset-2_walk-turn-left_normal_001", "normal", 3, 3, false, true}};  // mirrored: turns right
  const int p = mocap::kPastPoints - 1 + 5;  // the point 1 s ahead
  for (int r = 0; r < 6; ++r) {
    const double v = 0.5 + 0.1 * r, w = r < 3 ? 0.0 : -0.4;
    d.X(r, 2 * p) = static_cast<float>(v);
    d.X(r, 2 * mocap::kPoints + 2 * p) = static_cast<float>(std::cos(w));
    d.X(r, 2 * mocap::kPoints + 2 * p + 1) = static_cast<float>(std::sin(w));
  }
  const auto j = mocap::commandReference(d, 0.6, 3.0);
  const auto& f = j["motion_types"]["forward"];
  EXPECT_EQ(f["clips"], 1);
  EXPECT_NEAR(f["forward_velocity_mps"].get<double>(), 0.6, 1e-6);  // median of 0.5, 0.6, 0.7
  EXPECT_NEAR(f["scaled"]["forward_velocity_mps"].get<double>(), 0.6 * 0.6 / 3, 1e-6);
  const auto& t = j["motion_types"]["turn_right"];
  EXPECT_NEAR(t["yaw_rate_rad_s"].get<double>(), -0.4, 1e-6);
  EXPECT_NEAR(t["scaled"]["yaw_rate_rad_s"].get<double>(), -0.4 / 3, 1e-6);
  EXPECT_FALSE(j["motion_types"].contains("turn_left"));
}
