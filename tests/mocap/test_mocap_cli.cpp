// `stylewalk retarget` and `stylewalk dataset` as a user runs them, on a small folder of real clips
// (symlinked into /tmp; the mocap is never copied into the project).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "MocapTestData.hpp"
#include "stylewalk/io/Dataset.hpp"

namespace fs = std::filesystem;
namespace io = stylewalk::io;
namespace mt = stylewalk::mocap::test;

namespace {

using mt::runStylewalk;

nlohmann::json readJson(const fs::path& f) { return nlohmann::json::parse(std::ifstream(f)); }

// A folder with three clips of both skeletons, one normal-style turn that is trimmed, one style clip.
fs::path smallFolder(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / name;
  fs::remove_all(d);
  for (const std::string& rel : {std::string(mt::kStyleWalk), std::string(mt::kBandaiWalk),
                                std::string("bandai_namco_CC-BY-NC-4.0/dataset-2/dataset-2_walk-turn-left_normal_031.bvh"),
                                std::string("bandai_namco_CC-BY-NC-4.0/styles/elderly/dataset-2_walk_elderly_002.bvh")}) {
    fs::create_directories((d / rel).parent_path());
    fs::create_symlink(mt::clip(rel), d / rel);
  }
  return d;
}

// `stylewalk dataset IN --config IN_<name>.toml --out OUT_<name>` with `toml` as the [mocap.dataset] keys.
std::pair<int, std::string> datasetWith(const fs::path& in, const fs::path& out, const std::string& name,
                                        const std::string& toml) {
  const std::string cfg = in.string() + "_" + name + ".toml";
  std::ofstream(cfg) << "[mocap.dataset]\n" << toml;
  return runStylewalk("dataset " + in.string() + " --config " + cfg + " --out " + out.string() + "_" + name,
                      in.string() + ".log");
}

}  // namespace

// Must-show: a folder becomes one dataset with one command: 124/91 features, clips split by clip with their
// mirrored copies, styles from the folders, provenance and licences, no joint-limit violation.
TEST(MocapCli, DatasetOfAFolder) {
  REQUIRE_MOCAP();
  const fs::path in = smallFolder("stylewalk_mocap_cli_in"), out = in.string() + "_out";
  fs::remove_all(out);
  const auto [st, text] = runStylewalk("dataset " + in.string() + " --out " + out.string(), in.string() + ".log");
  ASSERT_EQ(st, 0) << text;
  const auto s = readJson(out / "summary.json");
  EXPECT_EQ(s["clips"], 4);
  EXPECT_EQ(s["input_size"], 124);
  EXPECT_EQ(s["output_size"], 91);
  EXPECT_EQ(s["joint_limit_violations"], 0);
  EXPECT_TRUE(s["non_commercial"].get<bool>());
  for (const char* k : {"samples", "max_stance_slip_m", "retarget_frames_per_s"}) EXPECT_TRUE(s.contains(k)) << k;
  const auto d = io::readDataset(out);
  EXPECT_EQ(d.samples(), s["samples"].get<int>());
  EXPECT_EQ(d.input_names[72], "s_l_hip_pitch");
  ASSERT_EQ(d.clips.size(), 8u);  // each clip and its mirrored copy
  std::set<std::string> styles;
  for (size_t i = 0; i < d.clips.size(); i += 2) {
    EXPECT_EQ(d.clips[i + 1].name, d.clips[i].name + "_mirrored");
    EXPECT_TRUE(d.clips[i + 1].mirrored);
    EXPECT_EQ(d.clips[i + 1].validation, d.clips[i].validation);  // never split a clip from its mirror
    EXPECT_EQ(d.clips[i + 1].count, d.clips[i].count);
    styles.insert(d.clips[i].style);
  }
  EXPECT_EQ(styles, (std::set<std::string>{"normal", "elderly"}));
  EXPECT_EQ(d.meta["licences"].size(), 2u);
  EXPECT_NE(d.meta["command"].get<std::string>().find("dataset"), std::string::npos);
  // 100STYLE: 20 s, 2 s trimmed -> 900 frames at 50 Hz -> 900 - 111 samples.
  EXPECT_EQ(d.clips[0].name, "100style_neutral_CC-BY-4.0/Neutral_FW");
  EXPECT_EQ(d.clips[0].count, 900 - 111);

  // --style picks the clips of one style only.
  const auto [st2, text2] =
      runStylewalk("dataset " + in.string() + " --style elderly --no-mirror --out " + out.string() + "_elderly", in.string() + ".log");
  ASSERT_EQ(st2, 0) << text2;
  const auto e = io::readDataset(out.string() + "_elderly");
  ASSERT_EQ(e.clips.size(), 1u);
  EXPECT_EQ(e.clips[0].style, "elderly");
  // A style-conditioned dataset: one style_<name> input per style, 1 on its own clips; other styles left out.
  const auto [st3, text3] = datasetWith(in, out, "styles", "styles = \"elderly,active\"\nmirror = false\n");
  ASSERT_EQ(st3, 0) << text3;
  const auto c = io::readDataset(out.string() + "_styles");
  ASSERT_EQ(c.inputSize(), 126);
  EXPECT_EQ(c.input_names[124], "style_elderly");
  EXPECT_EQ(c.input_names[125], "style_active");
  ASSERT_EQ(c.clips.size(), 1u);  // the elderly clip; no active one in the folder, the normal ones left out
  EXPECT_EQ(c.X(c.clips[0].first, 124), 1.0f);
  EXPECT_EQ(c.X(c.clips[0].first, 125), 0.0f);
  EXPECT_EQ(readJson(fs::path(out.string() + "_styles") / "summary.json")["clips_of_other_styles"], 3);
  // balance_styles repeats the smaller style's training clips: the one elderly clip against three normal ones
  const auto [st4, text4] = datasetWith(in, out, "balance", "styles = \"normal,elderly\"\nmirror = false\n"
                                                            "validation_fraction = 0.0\nbalance_styles = true\n");
  ASSERT_EQ(st4, 0) << text4;
  const auto b = io::readDataset(out.string() + "_balance");
  int elderly = 0;
  for (const auto& clip : b.clips) elderly += clip.style == "elderly";
  EXPECT_GE(elderly, 2) << "repeated";
  // reverse_styles: time-reversed copies of one style's forward clips only (the elderly walk, not the normal ones)
  const auto [st5, text5] = datasetWith(in, out, "reverse", "styles = \"normal,elderly\"\nmirror = false\n"
                                                            "reverse_forward = true\nreverse_styles = \"elderly\"\n");
  ASSERT_EQ(st5, 0) << text5;
  std::vector<std::string> reversed;
  for (const auto& clip : io::readDataset(out.string() + "_reverse").clips)
    if (clip.name.find("_reversed") != std::string::npos) reversed.push_back(clip.name);
  EXPECT_EQ(reversed, std::vector<std::string>{"bandai_namco_CC-BY-NC-4.0/styles/elderly/dataset-2_walk_elderly_002_reversed"});
  // a style to reverse that the dataset does not have fails early, naming the key
  const auto [st6, text6] =
      datasetWith(in, out, "reverse_bad", "styles = \"normal\"\nreverse_forward = true\nreverse_styles = \"elderly\"\n");
  EXPECT_NE(st6, 0);
  EXPECT_NE(text6.find("mocap.dataset.reverse_styles"), std::string::npos) << text6;
  EXPECT_FALSE(fs::exists(out.string() + "_reverse_bad"));
}

// Must-show: a malformed BVH in the folder: non-zero exit, the file and the line, no dataset left behind.
TEST(MocapCli, MalformedBvhLeavesNoDataset) {
  REQUIRE_MOCAP();
  const fs::path in = smallFolder("stylewalk_mocap_cli_bad"), out = in.string() + "_out";
  fs::remove_all(out);
  {
    std::ifstream src(mt::clip(mt::kBandaiWalk));
    std::ofstream bad(in / "broken.bvh");
    std::string line;
    for (int i = 0; i < 140 && std::getline(src, line); ++i) bad << line << "\n";
    bad << "1.0 2.0 oops\n";
  }
  const auto [st, text] = runStylewalk("dataset " + in.string() + " --out " + out.string(), in.string() + ".log");
  EXPECT_EQ(st, 2) << text;
  EXPECT_NE(text.find("broken.bvh:141:"), std::string::npos) << text;
  EXPECT_NE(text.find("expected"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "dataset.json"));
  EXPECT_FALSE(fs::exists(out / "inputs.f32"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
}

TEST(MocapCli, RetargetWritesARenderableLog) {
  REQUIRE_MOCAP();
  const fs::path out = fs::temp_directory_path() / "stylewalk_mocap_cli_retarget";
  fs::remove_all(out);
  const auto [st, text] =
      runStylewalk("retarget " + mt::clip(mt::kBandaiWalk).string() + " --no-render --out " + out.string(), out.string() + ".log");
  ASSERT_EQ(st, 0) << text;
  const auto s = readJson(out / "summary.json");
  EXPECT_EQ(s["skeleton"], "bandai");
  EXPECT_EQ(s["frames"], 444);  // 267 frames at 30 Hz -> 8.87 s at 50 Hz
  EXPECT_EQ(s["joint_limit_violations"], 0);
  std::ifstream log(out / "log.csv");
  std::string header;
  std::getline(log, header);
  EXPECT_EQ(header.rfind("t,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz,s_l_hip_pitch", 0), 0u) << header;
}
