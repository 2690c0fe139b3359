#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "MocapTestData.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/robot/MujocoModel.hpp"

namespace mocap = stylewalk::mocap;
namespace robot = stylewalk::robot;

namespace {

std::string replaceFirst(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

robot::MjModelPtr model() {
  static const auto m = robot::loadModel(robot::defaultModelPath());
  return m;
}

mocap::SkeletonMap styleMap() { return mocap::SkeletonMap::fromFile(mocap::defaultMappingDir() / "100style.toml"); }

// A smooth known motion: every joint swings inside its limits (shoulder rolls above their bound), the base
// turns and sways.
struct KnownMotion {
  std::vector<Eigen::Quaterniond> base;
  std::vector<robot::JointVector> s;
};

KnownMotion knownMotion(robot::RobotModel& rm, int frames, double rate, double shoulder_roll_min) {
  KnownMotion k;
  robot::JointVector lo = rm.jointLower(), hi = rm.jointUpper();
  for (const char* roll : {"l_shoulder_roll", "r_shoulder_roll"}) lo[rm.jointIndex(roll)] = shoulder_roll_min;
  const robot::JointVector mid = 0.5 * (lo + hi), amp = 0.35 * (hi - lo).cwiseMin(robot::JointVector::Constant(1.2));
  for (int f = 0; f < frames; ++f) {
    const double t = f / rate;
    robot::JointVector s;
    for (int j = 0; j < robot::kJoints; ++j) s[j] = mid[j] + amp[j] * std::sin(2 * M_PI * (0.3 + 0.05 * j) * t + j);
    k.s.push_back(s);
    k.base.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * std::sin(t), Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(0.1 * std::sin(2 * t), Eigen::Vector3d::UnitX())));
  }
  return k;
}

// A BVH of the 100STYLE joint names whose joints are the robot's links: each joint's world rotation is the one
// whose anatomical frame puts the link at its pose (R_bvh = C' F A', F = R_link R_rest'), written as local ZXY
// Euler angles; positions as 6 channels per joint (like the Bandai files) from the link origins.
std::string synthesiseBvh(robot::RobotModel& rm, const mocap::SkeletonMap& map, const mocap::Retargeter& r,
                          const KnownMotion& k, double rate) {
  // link index (kLinkNames) -> parent link index
  const std::array<int, mocap::kLinks> parent = {-1, 0, 1, 1, 3, 1, 5, 0, 7, 8, 0, 10, 11};
  const Eigen::Matrix3d& C = mocap::bvhToWorld();
  std::ostringstream h, m;
  std::array<int, mocap::kLinks> depth{};
  h << "HIERARCHY\n";
  for (int i = 0; i < mocap::kLinks; ++i) {
    depth[i] = parent[i] < 0 ? 0 : depth[parent[i]] + 1;
    h << std::string(2 * depth[i], ' ') << (i == 0 ? "ROOT " : "JOINT ") << map.segments[i].joint << "\n"
      << "{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    const bool leaf = i + 1 == mocap::kLinks || parent[i + 1] != i;
    if (leaf) {
      h << "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\n";
      const int up_to = i + 1 == mocap::kLinks ? -1 : parent[i + 1];
      for (int a = parent[i]; a != up_to; a = parent[a]) h << "}\n";
    }
  }
  m << "MOTION\nFrames: " << k.s.size() << "\nFrame Time: " << 1.0 / rate << "\n";
  m.precision(12);
  for (size_t f = 0; f < k.s.size(); ++f) {
    rm.setState(Eigen::Vector3d(0, 0, 1), k.base[f], k.s[f]);
    std::array<Eigen::Matrix3d, mocap::kLinks> Rw;
    std::array<Eigen::Vector3d, mocap::kLinks> pw;
    for (int i = 0; i < mocap::kLinks; ++i) {
      const auto H = rm.framePose(rm.frame(mocap::kLinkNames[i]));
      const Eigen::Matrix3d F = H.linear() * r.restOrientations()[i].transpose();
      Rw[i] = C.transpose() * F * map.segments[i].axes.transpose();
      pw[i] = H.translation();
      const Eigen::Matrix3d local = parent[i] < 0 ? Rw[i] : Rw[parent[i]].transpose() * Rw[i];
      const Eigen::Vector3d offset = 100.0 * (parent[i] < 0 ? Eigen::Vector3d(C.transpose() * pw[i])
                                                          : Eigen::Vector3d(Rw[parent[i]].transpose() * C.transpose() *
                                                                            (pw[i] - pw[parent[i]])));
      const Eigen::Vector3d zxy = local.eulerAngles(2, 0, 1) * (180.0 / M_PI);
      m << offset.x() << " " << offset.y() << " " << offset.z() << " " << zxy[0] << " " << zxy[1] << " " << zxy[2]
        << (i + 1 < mocap::kLinks ? " " : "\n");
    }
  }
  return h.str() + m.str();
}

}  // namespace

// Must-show: a BVH synthesised from known robot joint angles (our forward kinematics) is retargeted back to
// them with RMSE <= 0.05 rad.
TEST(Retarget, RecoversKnownJointAnglesFromASynthesisedBvh) {
  const auto map = styleMap();
  robot::RobotModel rm(model());
  mocap::RetargetParams p;
  p.stance_yaw_weight = 0;  // the orientation IK alone: the synthetic joints pivot the feet at random
  mocap::Retargeter r(model(), p);
  const double rate = 50;  // the retargeting rate: the synthesised frames are the retargeted ones
  const auto known = knownMotion(rm, 240, rate, r.params().shoulder_roll_min + 0.05);
  const auto bvh = mocap::parseBvh(synthesiseBvh(rm, map, r, known, rate), "synthetic.bvh");
  ASSERT_TRUE(map.matches(bvh.skeleton));
  const auto motion = mocap::retargetClip(r, bvh, map, 0, static_cast<int>(bvh.frames.size()));
  ASSERT_EQ(motion.size(), 240);
  double sq = 0, worst = 0;
  for (int f = 0; f < motion.size(); ++f) {
    const robot::JointVector e = motion.joints[f] - known.s[f];
    sq += e.squaredNorm();
    worst = std::max(worst, e.cwiseAbs().maxCoeff());
    EXPECT_LT(Eigen::AngleAxisd(motion.base_orientation[f].inverse() * known.base[f]).angle(), 1e-6);
  }
  const double rmse = std::sqrt(sq / (motion.size() * robot::kJoints));
  RecordProperty("rmse_rad", std::to_string(rmse));
  EXPECT_LE(rmse, 0.05);
  EXPECT_LT(worst, 0.2);
}

// The base follows from the contact vertex: it sits on the ground and the contact point does not move.
TEST(Retarget, LowestVertexIsOnTheGroundAndHeld) {
  const auto map = styleMap();
  robot::RobotModel rm(model());
  mocap::Retargeter r(model(), {});
  const auto known = knownMotion(rm, 120, 50, r.params().shoulder_roll_min + 0.05);
  const auto bvh = mocap::parseBvh(synthesiseBvh(rm, map, r, known, 50), "synthetic.bvh");
  const auto m = mocap::retargetClip(r, bvh, map, 0, 120);
  Eigen::Vector3d held = Eigen::Vector3d::Zero();
  int switches = 0;
  for (int f = 0; f < m.size(); ++f) {
    const auto c = r.soleCorners(m.base_orientation[f], m.joints[f]);
    const int contact = f > 0 ? m.contact[f - 1] : -1, next = m.contact[f];
    const Eigen::Vector3d p = m.base_position[f] + c[next];
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
    for (int k = 4 * (next / 4); k < 4 * (next / 4) + 4; ++k) EXPECT_GE(c[k].z(), c[next].z());  // lowest of its foot
    if (next == contact) {
      EXPECT_LT((p - held).norm(), 1e-9) << "frame " << f;
    }
    switches += next != contact;
    held = p;
  }
  EXPECT_GE(switches, 1);
}

TEST(Retarget, ShoulderRollBoundAndJointLimitsHold) {
  const auto map = styleMap();
  robot::RobotModel rm(model());
  mocap::Retargeter r(model(), {});
  // Targets asking for arms inside the torso (shoulder rolls far below the bound) and a hyper-extended knee.
  auto known = knownMotion(rm, 60, 50, -0.25);
  for (auto& s : known.s) s[rm.jointIndex("l_knee")] = 0.12;
  const auto bvh = mocap::parseBvh(synthesiseBvh(rm, map, r, known, 50), "synthetic.bvh");
  const auto m = mocap::retargetClip(r, bvh, map, 0, 60);
  for (const auto& s : m.joints) {
    EXPECT_GE(s[rm.jointIndex("l_shoulder_roll")], r.params().shoulder_roll_min - 1e-12);
    EXPECT_GE(s[rm.jointIndex("r_shoulder_roll")], r.params().shoulder_roll_min - 1e-12);
    EXPECT_TRUE((s.array() >= rm.jointLower().array() - 1e-12).all() && (s.array() <= rm.jointUpper().array() + 1e-12).all());
  }
  EXPECT_EQ(mocap::assess(r, m, 0.005).joint_limit_violations, 0);
}

TEST(SkeletonMap, BadMappingsAreInputErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_test_mapping";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "m.toml") << text;
    return dir / "m.toml";
  };
  EXPECT_THROW(mocap::SkeletonMap::fromFile(write("name = \"x\"\n")), stylewalk::io::InputError);  // no segments
  std::string all;
  for (auto n : mocap::kLinkNames) all += "[segment." + std::string(n) + "]\njoint = \"J\"\n";
  EXPECT_NO_THROW(mocap::SkeletonMap::fromFile(write(all)));
  EXPECT_THROW(mocap::SkeletonMap::fromFile(write(all + "bogus = 1\n")), stylewalk::io::InputError);
  try {
    mocap::SkeletonMap::fromFile(write(replaceFirst(all, "joint = \"J\"", "joint = \"J\"\naxes = \"+x +x +z\"")));
    FAIL();
  } catch (const stylewalk::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("segment.root_link.axes"), std::string::npos) << e.what();
  }
}
