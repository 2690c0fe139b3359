// `stylewalk generate` as a user runs it, with a test model: outputs, the log render reads, bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "MannTestModel.hpp"
#include "stylewalk/io/TickLog.hpp"

namespace fs = std::filesystem;

namespace {

// One folder per test: ctest runs the tests of this file in parallel processes.
fs::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return fs::temp_directory_path() / ("stylewalk_generate_cli_" + std::string(info->name()));
}

int generate(const std::string& args, std::string& output) {
  const auto log = testDir() / "output.txt";
  const int st =
      std::system((std::string(STYLEWALK_BINARY) + " generate " + args + " > " + log.string() + " 2>&1").c_str());
  std::stringstream s;
  s << std::ifstream(log).rdbuf();
  output = s.str();
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

nlohmann::json readJson(const fs::path& f) { return nlohmann::json::parse(std::ifstream(f)); }

class GenerateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    kTmp = testDir();
    fs::remove_all(kTmp);
    fs::create_directories(kTmp);
    stylewalk::generation::writeMann(kTmp / "osc.mann", stylewalk::test::oscillatorMannWeights());
    std::ofstream(kTmp / "schedule.toml") << "[[command]]\nt = 0\npreset = \"forward\"\n[[command]]\nt = 0.3\n"
                                             "motion = [0.0, 0.0]\n";
  }
  std::string model() const { return " --model " + (kTmp / "osc.mann").string(); }
  fs::path kTmp;
};

}  // namespace

TEST_F(GenerateCli, WritesTheLogTheSummaryAndARender) {
  std::string out;
  const auto dir = kTmp / "run";
  ASSERT_EQ(generate("--joystick " + (kTmp / "schedule.toml").string() + " --duration 0.6 --out " + dir.string() + model(), out), 0)
      << out;
  const auto log = stylewalk::io::readLog(dir / "log.csv");
  for (const char* c : {"t", "base_x", "base_qz", "s_l_knee", "s_r_elbow", "com_z", "angmom_z", "l_contact", "r_step_yaw"}) {
    EXPECT_NO_THROW(log.column(c)) << c;
  }
  // knots every eta T_DNN = 60 ms from 0 to the duration
  ASSERT_EQ(log.rows.size(), 11u);
  EXPECT_NEAR(log.rows[1][0] - log.rows[0][0], 0.06, 1e-9);
  EXPECT_NEAR(log.rows.back()[0], 0.6, 1e-9);
  const auto s = readJson(dir / "summary.json");
  for (const char* k : {"distance_m", "steps", "mean_step_length_m", "mean_step_time_s", "regenerations", "timing",
                        "ends_in_double_support", "max_joint_limit_excess_rad", "yaw_change_deg"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["command"], "generate");
  EXPECT_EQ(s["merge_index"], 5);
  EXPECT_EQ(s["regenerations"], 2);  // every 0.3 s: at 0 and 0.3
  EXPECT_TRUE(fs::exists(dir / s["render"].get<std::string>()));
}

TEST_F(GenerateCli, BadInputFailsEarlyNamingIt) {
  std::string out;
  const auto dir = kTmp / "bad";
  std::ofstream(kTmp / "bad.toml") << "[[command]]\nt = 0\npreset = \"sideways\"\n";
  std::ofstream(kTmp / "bad.mann") << "{\"format\":\"something else\"}\n";
  std::ofstream(kTmp / "noref.toml") << "[generation]\ncommand_reference = \"missing_reference.json\"\n";
  std::ofstream(kTmp / "builder.toml") << "[generation.joystick]\nbuilder = \"bezier\"\n";
  std::ofstream(kTmp / "typo.toml") << "[plant]\nfall_heigth = 0.3\n";  // one file serves every subcommand: checked here too
  const std::pair<std::string, std::string> cases[] = {
      {"--joystick forward --config " + (kTmp / "noref.toml").string() + model(), "missing_reference.json"},
      {"--joystick forward --config " + (kTmp / "builder.toml").string() + model(), "bezier"},
      {"--joystick forward --config " + (kTmp / "typo.toml").string() + model(), "plant.fall_heigth"},
      {"--joystick random:abc" + model(), "random:abc"},
      {"--joystick " + (kTmp / "bad.toml").string() + model(), "bad.toml"},
      {"--joystick forward --model " + (kTmp / "bad.mann").string(), "bad.mann"},
      {"--joystick forward --model " + (kTmp / "missing.mann").string(), "missing.mann"},
      {"--joystick sideways" + model(), "sideways"}};
  for (const auto& [args, name] : cases) {
    EXPECT_EQ(generate(args + " --out " + dir.string() + " --no-render", out), 2) << args << "\n" << out;
    EXPECT_NE(out.find(name), std::string::npos) << out;
    EXPECT_FALSE(fs::exists(dir / "summary.json"));
    EXPECT_FALSE(fs::exists(dir / "log.csv"));
  }
}
