// The whole mocap folder becomes one dataset with one command (label long: ~10-20 s on 2 cores).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "MocapTestData.hpp"
#include "stylewalk/io/Dataset.hpp"

namespace fs = std::filesystem;
namespace mt = stylewalk::mocap::test;

TEST(MocapFolder, OneCommandOneDataset) {
  REQUIRE_MOCAP();
  const fs::path out = fs::temp_directory_path() / "stylewalk_mocap_folder";
  fs::remove_all(out);
  const auto [st, text] = mt::runStylewalk("dataset " + mt::mocapDir().string() + " --out " + out.string(),
                                           out.string() + ".log");
  ASSERT_EQ(st, 0) << text;
  const auto s = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(s["clips"], 246);  // 247 files, the run Neutral_FR left out
  EXPECT_EQ(s["input_size"], 124);
  EXPECT_EQ(s["output_size"], 91);
  EXPECT_EQ(s["joint_limit_violations"], 0);
  EXPECT_GT(s["samples"].get<int>(), 100000);
  EXPECT_LE(s["max_penetration_m"].get<double>(), 0.021);
  EXPECT_LE(s["step_slip_p95_m"].get<double>(), 0.005);
  // 2 of 6154 steps are above 1 cm (1.04 and 1.08 cm) with the support foot's yaw held
  EXPECT_LE(s["steps_slip_over_1cm"].get<double>(), 0.001 * s["steps"].get<double>());
  EXPECT_LE(s["max_stance_slip_m"].get<double>(), 0.015);
  RecordProperty("summary", s.dump());
  const auto d = stylewalk::io::readDataset(out);
  EXPECT_EQ(d.samples(), s["samples"].get<int>());
  EXPECT_GT(d.rows(true).size(), 0u);
}
