// `stylewalk style-eval` end to end on a few clips of two styles and one short walk per style: the outputs and
// their keys, the robot's gait read at human scale, a rerun that reuses the walks, and bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../mocap/MocapTestData.hpp"

namespace fs = std::filesystem;
namespace mt = stylewalk::mocap::test;
using Json = nlohmann::json;

namespace {

// A mocap folder of links to `clips` (paths under the mocap folder, the same relative names).
fs::path subset(const fs::path& dir, const std::vector<std::string>& clips) {
  fs::remove_all(dir);
  for (const auto& c : clips) {
    fs::create_directories((dir / c).parent_path());
    fs::create_symlink(mt::clip(c), dir / c);
  }
  return dir;
}

const std::vector<std::string> kClips = {
    "bandai_namco_CC-BY-NC-4.0/dataset-1/dataset-1_walk_normal_001.bvh",
    "bandai_namco_CC-BY-NC-4.0/dataset-1/dataset-1_walk_normal_002.bvh",
    "bandai_namco_CC-BY-NC-4.0/dataset-2/dataset-2_walk-turn-left_normal_001.bvh",
    "bandai_namco_CC-BY-NC-4.0/dataset-2/dataset-2_walk-turn-right_normal_002.bvh",
    "bandai_namco_CC-BY-NC-4.0/styles/masculine/dataset-2_walk_masculine_002.bvh",
    "bandai_namco_CC-BY-NC-4.0/styles/masculine/dataset-2_walk_masculine_004.bvh",
    "bandai_namco_CC-BY-NC-4.0/styles/masculine/dataset-2_walk-turn-left_masculine_003.bvh",
    "bandai_namco_CC-BY-NC-4.0/styles/masculine/dataset-2_walk-turn-right_masculine_010.bvh"};

double sum(const Json& matrix) {
  double s = 0;
  for (const auto& row : matrix)
    for (const auto& v : row) s += v.get<double>();
  return s;
}

}  // namespace

TEST(StyleEvalCli, ClassifiesTheMocapAndTheRobotsWalks) {
  REQUIRE_MOCAP();
  const fs::path d = fs::temp_directory_path() / "stylewalk_style_eval";
  fs::remove_all(d);
  const fs::path mocap = subset(d / "mocap", kClips), out = d / "out";
  const std::string common = "style-eval --out " + out.string() + " --mocap " + mocap.string() +
                             " --styles normal,masculine --commands forward --folds 4 --jobs 2";
  const std::string args = common + " --duration 12 --settle 2";
  const auto [rc, log] = mt::runStylewalk(args, d / "run.txt");
  ASSERT_EQ(rc, 0) << log;
  const Json j = Json::parse(std::ifstream(out / "style_eval.json"));
  EXPECT_EQ(j["styles"], Json({"normal", "masculine"}));
  EXPECT_EQ(j["mocap_clips"].get<int>(), 8);
  EXPECT_EQ(sum(j["mocap_confusion"]), 8);
  EXPECT_EQ(j["mocap_confusion"][0].size(), 3u);  // the two styles and "no gait cycle"
  EXPECT_GE(j["mocap_accuracy"].get<double>(), 0.5);
  EXPECT_EQ(j["robot_runs"].get<int>(), 2);
  EXPECT_EQ(sum(j["robot_confusion"]), 2);
  ASSERT_TRUE(j["robot_accuracy"].is_number());
  for (const auto& run : j["runs"]) {
    EXPECT_FALSE(run["fell"].get<bool>()) << run;
    EXPECT_GE(run["cycles"].get<int>(), 1) << run;
  }
  // The robot walks at gamma 0.6 and eta 3: read back at human scale its cadence and stride are the mocap's
  // order (unscaled they would be a third and 0.6 of it).
  for (const char* s : {"normal", "masculine"})
    for (const char* f : {"cadence_spm_ratio", "stride_m_ratio"}) {
      ASSERT_TRUE(j["gait"][s][f].is_number()) << s << " " << f;
      EXPECT_GT(j["gait"][s][f].get<double>(), 0.67) << s << " " << f;
      EXPECT_LT(j["gait"][s][f].get<double>(), 1.5) << s << " " << f;
    }
  for (const char* f : {"confusion.png", "report.md", "mocap_cycles.csv", "robot_cycles.csv", "posture/normal.png",
                        "posture/masculine.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  std::stringstream report;
  report << std::ifstream(out / "report.md").rdbuf();
  EXPECT_NE(report.str().find("| normal forward |"), std::string::npos) << report.str();

  // A rerun reuses the finished walks (their folders untouched) and gives the same figures.
  const auto walk_log = out / "robot" / "normal_forward" / "log.csv";
  const auto stamp = fs::last_write_time(walk_log);
  const auto [rc2, log2] = mt::runStylewalk(args, d / "rerun.txt");
  ASSERT_EQ(rc2, 0) << log2;
  EXPECT_EQ(fs::last_write_time(walk_log), stamp);
  const Json again = Json::parse(std::ifstream(out / "style_eval.json"));
  EXPECT_EQ(again["robot_confusion"], j["robot_confusion"]);
  EXPECT_EQ(again["mocap_accuracy"], j["mocap_accuracy"]);
  // with another walk option the walks are not reused: they walk again
  const auto [rc3, log3] = mt::runStylewalk(common + " --duration 12 --settle 2.5", d / "settle.txt");
  ASSERT_EQ(rc3, 0) << log3;
  EXPECT_EQ(fs::last_write_time(walk_log), stamp);  // --settle is not a walk option: reused
  const auto [rc4, log4] = mt::runStylewalk(common + " --duration 11 --settle 2", d / "duration.txt");
  ASSERT_EQ(rc4, 0) << log4;
  EXPECT_NE(fs::last_write_time(walk_log), stamp);  // --duration is: walked again
  fs::remove_all(d);
}

TEST(StyleEvalCli, BadInputIsNamed) {
  REQUIRE_MOCAP();
  const fs::path d = fs::temp_directory_path() / "stylewalk_style_eval_bad";
  fs::remove_all(d);
  fs::create_directories(d);
  const auto [rc, log] = mt::runStylewalk("style-eval --out " + (d / "o").string() + " --styles normal,grumpy --no-robot", d / "a.txt");
  EXPECT_EQ(rc, 2) << log;
  EXPECT_NE(log.find("'grumpy'"), std::string::npos) << log;
  EXPECT_NE(log.find("elderly"), std::string::npos) << log;  // the known ones are listed
  const auto [rc2, log2] = mt::runStylewalk("style-eval --out " + (d / "o").string() + " --mocap " + (d / "none").string() + " --no-robot", d / "b.txt");
  EXPECT_EQ(rc2, 2) << log2;
  EXPECT_NE(log2.find("mocap"), std::string::npos) << log2;
  const fs::path only_normal = subset(d / "normal", {kClips[0]});
  const auto [rc3, log3] = mt::runStylewalk("style-eval --out " + (d / "o").string() + " --mocap " + only_normal.string() +
                                                " --styles normal,masculine --no-robot", d / "c.txt");
  EXPECT_EQ(rc3, 2) << log3;
  EXPECT_NE(log3.find("masculine"), std::string::npos) << log3;
  const auto [rc4, log4] = mt::runStylewalk("style-eval --out " + (d / "o").string() + " --commands forward,sideways", d / "e.txt");
  EXPECT_EQ(rc4, 2) << log4;  // before any clip is retargeted or any walk run
  EXPECT_NE(log4.find("'sideways'"), std::string::npos) << log4;
  EXPECT_FALSE(fs::exists(d / "o" / "style_eval.json"));
  fs::remove_all(d);
}
