#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../mocap/MocapTestData.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/mocap/Bvh.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/style/GaitFeatures.hpp"

namespace mocap = stylewalk::mocap;
namespace robot = stylewalk::robot;
namespace style = stylewalk::style;
namespace mt = stylewalk::mocap::test;
namespace fs = std::filesystem;

namespace {

robot::MjModelPtr model() {
  static const auto m = robot::loadModel(robot::defaultModelPath());
  return m;
}

// A real walking clip, retargeted as for the dataset.
mocap::RobotMotion retargeted(const char* clip) {
  mocap::Retargeter r(model(), {});
  const auto file = mt::clip(clip);
  const auto bvh = mocap::readBvh(file);
  const auto map = mocap::findMapping(mocap::defaultMappingDir(), bvh.skeleton, file);
  const auto [first, count] = mocap::trimmedRange(bvh, map, file.stem().string());
  return mocap::retargetClip(r, bvh, map, first, count);
}

const mocap::RobotMotion& bandaiWalk() {
  static const mocap::RobotMotion m = retargeted(mt::kBandaiWalk);
  return m;
}

int feature(const std::string& name) {
  const auto& n = style::gaitFeatureNames();
  return static_cast<int>(std::find(n.begin(), n.end(), name) - n.begin());
}

double medianOf(const std::vector<style::GaitCycle>& cycles, const std::string& name) {
  std::vector<double> v;
  for (const auto& c : cycles) v.push_back(c.features[feature(name)]);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

TEST(GaitFeatures, AHumanWalkHasHumanCadenceAndStride) {
  REQUIRE_MOCAP();
  robot::RobotModel rm(model());
  const auto cycles = style::gaitCycles(rm, bandaiWalk(), {});
  ASSERT_GE(cycles.size(), 3u);
  for (const auto& c : cycles) ASSERT_EQ(c.features.size(), static_cast<long>(style::gaitFeatureNames().size()));
  // A person walks at 90-130 steps/min; the retargeted stride is the robot's (its legs are shorter).
  EXPECT_GT(medianOf(cycles, "cadence_spm"), 90);
  EXPECT_LT(medianOf(cycles, "cadence_spm"), 130);
  EXPECT_GT(medianOf(cycles, "stride_m"), 0.5);
  EXPECT_LT(medianOf(cycles, "stride_m"), 1.5);
  EXPECT_GT(medianOf(cycles, "double_support"), 0.0);
  EXPECT_LT(medianOf(cycles, "double_support"), 0.6);
  EXPECT_GT(medianOf(cycles, "arm_swing_m"), 0.05);  // the arms swing
  for (size_t i = 1; i < cycles.size(); ++i) EXPECT_GE(cycles[i].start, cycles[i - 1].start + cycles[i - 1].duration - 1e-9);
}

// The mirrored walk is the same gait: the two arms are averaged with the right one mirrored onto the left.
TEST(GaitFeatures, TheMirroredWalkHasTheSameFeatures) {
  REQUIRE_MOCAP();
  robot::RobotModel rm(model());
  const auto walk = retargeted(mt::kStyleWalk);  // 20 s: many cycles, so that the medians are steady
  const auto a = style::gaitCycles(rm, walk, {});
  const auto b = style::gaitCycles(rm, mocap::Mirror(rm)(walk), {});
  ASSERT_GE(b.size(), 8u);
  for (const char* f : {"cadence_spm", "stride_m", "shoulder_roll_mean", "shoulder_pitch_amp", "elbow_mean", "arm_swing_m",
                        "torso_pitch_mean"})
    EXPECT_NEAR(medianOf(b, f), medianOf(a, f), 0.1 * std::abs(medianOf(a, f)) + 0.01) << f;
}

// A robot motion is the human's with lengths x gamma and durations x eta: at its GaitScale its cadence and
// stride are the human's.
TEST(GaitFeatures, TheGenerationScalingsAreUndone) {
  REQUIRE_MOCAP();
  robot::RobotModel rm(model());
  const auto& h = bandaiWalk();
  mocap::RobotMotion r = h;  // eta = 3: every frame held three frames; gamma = 0.6 on the base's ground path
  r.base_position.clear(), r.base_orientation.clear(), r.joints.clear(), r.contact.clear();
  for (int k = 0; k < h.size(); ++k)
    for (int rep = 0; rep < 3; ++rep) {
      Eigen::Vector3d p = h.base_position[k];
      p.head<2>() *= 0.6;
      r.base_position.push_back(p), r.base_orientation.push_back(h.base_orientation[k]), r.joints.push_back(h.joints[k]);
    }
  const auto human = style::gaitCycles(rm, h, {});
  const auto robot_scaled = style::gaitCycles(rm, r, {0.6, 3.0});
  ASSERT_FALSE(robot_scaled.empty());
  EXPECT_NEAR(medianOf(robot_scaled, "cadence_spm"), medianOf(human, "cadence_spm"), 0.05 * medianOf(human, "cadence_spm"));
  EXPECT_NEAR(medianOf(robot_scaled, "stride_m"), medianOf(human, "stride_m"), 0.05 * medianOf(human, "stride_m"));
  // Read with other scalings, the same motion gives other figures: half the time scaling, half the cadence.
  const auto other = style::gaitCycles(rm, r, {0.3, 1.5});
  ASSERT_FALSE(other.empty());
  EXPECT_NEAR(medianOf(other, "cadence_spm"), 0.5 * medianOf(human, "cadence_spm"), 0.05 * medianOf(human, "cadence_spm"));
  EXPECT_NEAR(medianOf(other, "stride_m"), 2 * medianOf(human, "stride_m"), 0.1 * medianOf(human, "stride_m"));
}

TEST(GaitFeatures, StandingHasNoGaitCycle) {
  REQUIRE_MOCAP();
  robot::RobotModel rm(model());
  mocap::RobotMotion m = bandaiWalk();
  std::fill(m.base_position.begin(), m.base_position.end(), m.base_position.front());
  std::fill(m.base_orientation.begin(), m.base_orientation.end(), m.base_orientation.front());
  std::fill(m.joints.begin(), m.joints.end(), m.joints.front());
  EXPECT_TRUE(style::gaitCycles(rm, m, {}).empty());
}

// The features of a closed-loop run come from its log: the motion read back is the one written, and a run's
// motion ends where it fell.
TEST(GaitFeatures, AMotionLogReadsBack) {
  REQUIRE_MOCAP();
  const fs::path dir = fs::temp_directory_path() / "stylewalk_gait_log";
  fs::create_directories(dir);
  const auto& m = bandaiWalk();
  mocap::writeMotionLog(dir / "log.csv", m);
  const auto back = mocap::readMotionLog(dir / "log.csv", m.rate);
  ASSERT_EQ(back.size(), m.size());
  for (int k = 0; k < m.size(); k += 37) {
    EXPECT_LT((back.base_position[k] - m.base_position[k]).norm(), 1e-6);
    EXPECT_LT((back.joints[k] - m.joints[k]).cwiseAbs().maxCoeff(), 1e-6);
  }
  EXPECT_EQ(mocap::readMotionLog(dir / "log.csv", m.rate, 1.0).size(), m.size() - static_cast<int>(m.rate));
  EXPECT_EQ(mocap::readMotionLog(dir / "log.csv", m.rate / 2).size(), (m.size() + 1) / 2);

  std::ifstream in(dir / "log.csv");
  std::ofstream out(dir / "fell.csv");
  std::string line;
  std::getline(in, line);
  out << line << ",fallen\n";
  for (int k = 0; std::getline(in, line); ++k) out << line << "," << (k >= 100 ? 1 : 0) << "\n";
  out.close();
  EXPECT_EQ(mocap::readMotionLog(dir / "fell.csv", m.rate).size(), 100);
  EXPECT_THROW(mocap::readMotionLog(dir / "fell.csv", m.rate, 5.0), stylewalk::io::InputError);  // fell before 5 s
  std::ofstream(dir / "bad.csv") << "t,base_x\n0,0\n";
  EXPECT_THROW(mocap::readMotionLog(dir / "bad.csv", m.rate), stylewalk::io::InputError);
  fs::remove_all(dir);
}
