#include <gtest/gtest.h>

#include <random>

#include "MocapTestData.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/mocap/Bvh.hpp"

namespace mocap = stylewalk::mocap;
namespace io = stylewalk::io;

namespace {

// Root with 6 channels, a child with Bandai-style 6 channels (ZXY), a grandchild with 3 (YXZ) and an end site.
const char* kSmall = R"(HIERARCHY
ROOT Hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation Zrotation
  JOINT Spine
  {
    OFFSET 0 10 0
    CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
    JOINT Head
    {
      OFFSET 0 20 0
      CHANNELS 3 Yrotation Xrotation Zrotation
      End Site
      {
        OFFSET 0 5 0
      }
    }
  }
}
MOTION
Frames: 2
Frame Time: 0.02
100 90 50 0 0 0 0 10 0 0 0 0 0 0 0
100 90 50 90 0 0 0 10 0 90 0 0 0 0 0
)";

std::string errorOf(const std::string& text) {
  try {
    mocap::parseBvh(text, "test.bvh");
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Bvh, ParsesHierarchyChannelsAndUnits) {
  const auto b = mocap::parseBvh(kSmall, "small.bvh");
  ASSERT_EQ(b.skeleton.joints.size(), 3u);
  EXPECT_EQ(b.skeleton.channels, 15);
  EXPECT_EQ(b.skeleton.joints[1].parent, 0);
  EXPECT_EQ(b.skeleton.joints[2].channels[0], mocap::Channel::Yrotation);
  EXPECT_EQ(b.skeleton.joints[2].first_channel, 12);
  EXPECT_TRUE(b.skeleton.joints[2].has_end_site);
  EXPECT_NEAR(b.skeleton.joints[2].end_site.y(), 0.05, 1e-12);  // cm -> m
  EXPECT_DOUBLE_EQ(b.frame_time, 0.02);
  EXPECT_EQ(b.frames.size(), 2u);
  EXPECT_EQ(b.skeleton.find("Head"), 2);
  EXPECT_EQ(b.skeleton.find("Tail"), -1);
}

TEST(Bvh, ForwardKinematicsConvertsToZUp) {
  const auto b = mocap::parseBvh(kSmall, "small.bvh");
  const auto p0 = mocap::poseAt(b, 0);
  // Root at (100, 90, 50) cm in Y-up -> (z, x, y) = (0.5, 1.0, 0.9) m; the spine goes up (+z).
  EXPECT_TRUE(p0.position[0].isApprox(Eigen::Vector3d(0.5, 1.0, 0.9), 1e-12));
  EXPECT_TRUE((p0.position[2] - p0.position[0]).isApprox(Eigen::Vector3d(0, 0, 0.3), 1e-12));
  // Frame 1: root yaw 90 deg about BVH +Y (up) and the spine rolled 90 deg about its Z: the head offset
  // (0, 20, 0) cm is turned by the spine's Z rotation to -X_bvh, then by the root's yaw to +Z_bvh -> +x world.
  const auto p1 = mocap::poseAt(b, 1);
  EXPECT_TRUE((p1.position[2] - p1.position[1]).isApprox(Eigen::Vector3d(0.2, 0, 0), 1e-9));
  EXPECT_NEAR(p1.rotation[1].determinant(), 1.0, 1e-12);
}

void expectError(const std::string& text, const std::string& where, const std::string& what) {
  const std::string e = errorOf(text);
  EXPECT_NE(e.find("test.bvh:" + where + ":"), std::string::npos) << e;
  EXPECT_NE(e.find(what), std::string::npos) << e;
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

TEST(Bvh, MalformedFilesNameFileLineAndWhatWasExpected) {
  const std::string s = kSmall;
  expectError(s.substr(0, s.size() - 20), "25", "expected 15 channel values in frame 2, got 6");  // truncated
  expectError(s.substr(0, s.size() - 37), "25", "expected frame 2 of 2, got end of file");
  expectError(replaced(s, "90 0 0 0 0 0\n", "90 0 0 0 x 0\n"), "25", "a channel value (a number), got 'x'");
  expectError(replaced(s, "100 90 50 90 0 0 0 10 0 90 0 0 0 0 0", "100 90 50 90 0 0 0 10 0 90 0 0 0 0"), "25",
              "expected 15 channel values in frame 2, got 14");
  expectError(replaced(s, "100 90 50 90 0 0 0 10 0 90 0 0 0 0 0", "100 90 50 90 0 0 0 10 0 90 0 0 0 0 0 7"), "25",
              "got more");
  expectError(replaced(s, "Yrotation Xrotation Zrotation\n      End", "Yrotation Wrotation Zrotation\n      End"), "13",
              "expected a channel name");
  expectError(replaced(s, "CHANNELS 3", "CHANNELS 7"), "13", "a channel count (an integer in [0, 6])");
  expectError(replaced(s, "MOTION", "MOTON"), "21", "expected 'MOTION', got 'MOTON'");
  expectError(replaced(s, "Frame Time: 0.02", "Frame Time: 0"), "23", "positive frame time");
  expectError(replaced(s, "OFFSET 0 20 0", "OFFSET 0 20"), "13", "an OFFSET coordinate (a number), got 'CHANNELS'");
  expectError("", "1", "expected 'HIERARCHY', got end of file");
  expectError(replaced(s, "Frames: 2", "Frames: 0"), "22", "the frame count (an integer in [1, 10000000]), got 0");
  // a binary file: its bytes are not echoed raw, and a long token is cut
  const std::string binary = std::string("\x89PNG\x01\x02") + std::string(100, 'A');
  const std::string m = errorOf(binary);
  EXPECT_NE(m.find("got '\\x89PNG"), std::string::npos) << m;
  EXPECT_NE(m.find("... (106 bytes)"), std::string::npos) << m;
  for (const char c : m) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << m;
}

TEST(Bvh, ReadingAMissingFileIsAnInputError) {
  EXPECT_THROW(mocap::readBvh("/nonexistent/clip.bvh"), io::InputError);
}

// Mutated copies (deleted, duplicated, replaced bytes) never crash: each is an InputError or a valid parse.
TEST(Bvh, FuzzedCopiesAreErrorsOrValidParses) {
  std::mt19937 rng(7);
  const std::string base = kSmall;
  const std::string alphabet = "0123456789 .-\n{}ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz:";
  int errors = 0, valid = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string s = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const size_t pos = rng() % s.size();
      switch (rng() % 4) {
        case 0: s.erase(pos, 1 + rng() % 8); break;
        case 1: s.insert(pos, s.substr(pos, 1 + rng() % 8)); break;
        case 2: s[pos] = alphabet[rng() % alphabet.size()]; break;
        default: s.resize(pos); break;
      }
    }
    try {
      const auto b = mocap::parseBvh(s, "fuzz.bvh");
      for (size_t k = 0; k < b.frames.size(); ++k) mocap::poseAt(b, static_cast<int>(k));
      ++valid;
    } catch (const io::InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("fuzz.bvh:", 0), 0u) << e.what();
      ++errors;
    }
  }
  EXPECT_GT(errors, 1000);
  EXPECT_GT(valid, 10);
}

TEST(Bvh, ReadsBothRealSkeletons) {
  REQUIRE_MOCAP();
  const auto a = mocap::readBvh(mocap::test::clip(mocap::test::kStyleWalk));
  EXPECT_EQ(a.skeleton.joints.size(), 23u);
  EXPECT_EQ(a.skeleton.channels, 72);
  EXPECT_NEAR(a.rate(), 60.0, 0.01);
  const auto b = mocap::readBvh(mocap::test::clip(mocap::test::kBandaiWalk));
  EXPECT_EQ(b.skeleton.joints.size(), 22u);
  EXPECT_EQ(b.skeleton.channels, 132);
  EXPECT_NEAR(b.rate(), 30.0, 0.01);
  // Upright: the head above the hips, the hips about 0.9-1.0 m above the feet.
  for (const auto* bvh : {&a, &b}) {
    const auto p = mocap::poseAt(*bvh, 0);
    const int hips = bvh->skeleton.find("Hips"), head = bvh->skeleton.find("Head");
    EXPECT_GT(p.position[head].z() - p.position[hips].z(), 0.4);
    EXPECT_GT(p.position[hips].z(), 0.8);
  }
}
