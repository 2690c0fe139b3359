// The shipped models driven by the joystick, as `stylewalk generate` runs them: the generation must-shows, for
// the default (models/mann/default.mann, experts 256 wide) and the authors' width (models/mann/mann512.mann).
// Run at eta = 1 (the network's own time: step times are the model's) and the default gamma = 0.6 (distances are
// the scaled ones a plan would carry).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/math/SO3.hpp"
#include "stylewalk/robot/RobotModel.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

const fs::path kTmp = fs::temp_directory_path() / "stylewalk_mann_default";

// Runs `stylewalk generate --joystick JOYSTICK --duration 10` with the shipped model MODEL (file name in
// models/mann) into kTmp/MODEL/NAME; returns its summary.json.
Json runGenerate(const std::string& model, const std::string& joystick, const std::string& name = "") {
  const auto out = kTmp / model / (name.empty() ? joystick : name);  // one folder per run: ctest runs tests in parallel
  fs::create_directories(out);
  std::ofstream(out / "eta1.toml") << "[generation]\ntime_scaling = 1.0\n";
  const auto file = fs::path(STYLEWALK_ROOT) / "models" / "mann" / model;
  const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick " + joystick +
                          " --duration 10 --no-render --model " + file.string() + " --config " +
                          (out / "eta1.toml").string() + " --out " + out.string() + " > " +
                          (out / "output.txt").string() + " 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return Json::parse(std::ifstream(out / "summary.json"));
}

class MannDefault : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(MannDefault, ForwardWalksWithAlternatingStepsWithinTheJointLimits) {
  const Json s = runGenerate(GetParam(), "forward");
  EXPECT_GE(s["distance_m"].get<double>(), 2.0);
  EXPECT_LE(s["distance_m"].get<double>(), 6.0);
  EXPECT_GT(s["final_base_xy"][0].get<double>(), 2.0);  // forward, not anywhere
  const auto& landings = s["landings"];
  ASSERT_GE(landings.size(), 10u);
  for (size_t i = 1; i < landings.size(); ++i) {
    EXPECT_NE(landings[i]["foot"], landings[i - 1]["foot"]) << "landing " << i;
    // the first landing from standing may be a quick 5 cm adjustment (the 512-wide model's): the gait from the 2nd
    if (i < 2) continue;
    const double dt = landings[i]["t_s"].get<double>() - landings[i - 1]["t_s"].get<double>();
    EXPECT_GE(dt, 0.3) << "landing " << i;
    EXPECT_LE(dt, 1.0) << "landing " << i;
  }
  EXPECT_EQ(s["max_joint_limit_excess_rad"].get<double>(), 0.0);  // no prediction had to be clamped
  const auto log = stylewalk::io::readLog(kTmp / GetParam() / "forward" / "log.csv");
  stylewalk::robot::RobotModel model(stylewalk::robot::loadModel(stylewalk::robot::defaultModelPath()));
  for (int j = 0; j < stylewalk::robot::kJoints; ++j) {
    const int c = log.column("s_" + std::string(stylewalk::robot::kJointNames[j]));
    for (const auto& row : log.rows) {
      EXPECT_GE(row[c], model.jointLower()[j] - 1e-9);
      EXPECT_LE(row[c], model.jointUpper()[j] + 1e-9);
    }
  }
}

// the tracked yaw rate (unwrapped: at eta 1 a 10 s turn goes past 180 deg)
double yawRate(const Json& s) { return s["tracking"]["segments"][0]["yaw_rate_deg_s"].get<double>(); }

// relative to the forward run, which drifts by itself (up to about -1.7 deg/s)
TEST_P(MannDefault, LeftTurnsLeftAndRightTurnsRight) {
  const double forward = yawRate(runGenerate(GetParam(), "forward", "forward_yaw"));
  EXPECT_GT(yawRate(runGenerate(GetParam(), "left")), forward + 5.0);
  EXPECT_LT(yawRate(runGenerate(GetParam(), "right")), forward - 5.0);
}

TEST_P(MannDefault, StopStaysInDoubleSupport) {
  const Json s = runGenerate(GetParam(), "stop");
  EXPECT_TRUE(s["ends_in_double_support"].get<bool>());
  EXPECT_LT(s["distance_m"].get<double>(), 0.1);
}

TEST_P(MannDefault, WalkingThenStopEndsInDoubleSupport) {
  fs::create_directories(kTmp / GetParam());
  const auto schedule = kTmp / GetParam() / "walk_stop.toml";
  std::ofstream(schedule) << "[[command]]\nt = 0\npreset = \"forward\"\n[[command]]\nt = 4\npreset = \"stop\"\n";
  const Json s = runGenerate(GetParam(), schedule.string(), "walk_stop");
  EXPECT_GT(s["distance_m"].get<double>(), 0.5);
  EXPECT_TRUE(s["ends_in_double_support"].get<bool>());
  ASSERT_FALSE(s["landings"].empty());
  EXPECT_LT(s["landings"].back()["t_s"].get<double>(), 8.0);  // standing still for the last 2 s
}

// The shipped default at the paper's eta 3 follows the joystick: the achieved / reference (training set) ratio of
// the forward speed and of the turning yaw rate lies within 0.75-1.25 (20 s from standing; the first 2 s of
// each command left out).
TEST(MannDefaultTracking, ForwardAndTurnsFollowTheDataReference) {
  for (const char* joystick : {"forward", "left", "right"}) {
    const auto out = kTmp / "tracking" / joystick;
    fs::create_directories(out);
    const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick " + joystick +
                            " --duration 20 --no-render --out " + out.string() + " > " + (out / "output.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Json seg = Json::parse(std::ifstream(out / "summary.json"))["tracking"]["segments"][0];
    const char* ratio = std::string(joystick) == "forward" ? "velocity_ratio" : "yaw_rate_ratio";
    EXPECT_GE(seg[ratio].get<double>(), 0.75) << joystick << ": " << seg.dump();
    EXPECT_LE(seg[ratio].get<double>(), 1.25) << joystick << ": " << seg.dump();
    EXPECT_GE(seg["velocity_ratio"].get<double>(), 0.75) << joystick << ": walks on while turning";
  }
}

// A stop after walking forward ends standing within 2 s, at every moment of the gait cycle (stop commands 0.25 s
// apart over 1.5 s of steady walking). The shipped default's closing steps are sped up (generation.stop_speedup
// 2): measured 0.57-1.80 s over 12 moments; without the speed-up 6 of those 12 took 2.2-2.8 s.
TEST(MannDefaultTracking, AStopAfterWalkingStandsWithinTwoSeconds) {
  for (int k = 0; k < 6; ++k) {
    const double t_stop = 6.0 + 0.25 * k;
    const auto out = kTmp / "stop" / std::to_string(k);
    fs::create_directories(out);
    std::ofstream(out / "schedule.toml") << "[[command]]\nt = 0\npreset = \"forward\"\n[[command]]\nt = " << t_stop
                                         << "\npreset = \"stop\"\n";
    const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick " + (out / "schedule.toml").string() +
                            " --duration " + std::to_string(t_stop + 5) + " --no-render --out " + out.string() + " > " +
                            (out / "output.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Json seg = Json::parse(std::ifstream(out / "summary.json"))["tracking"]["segments"][1];
    ASSERT_EQ(seg["type"], "stop");
    ASSERT_FALSE(seg["stop_latency_s"].is_null()) << "stop at " << t_stop << ": standing at the end";
    EXPECT_LE(seg["stop_latency_s"].get<double>(), 2.0) << "stop at " << t_stop;
  }
}

// In a turn each foot's path is an arc of its own radius: footsteps scaled by gamma relative to the other foot
// keep the feet apart (the paper's per-foot scaling draws them to 5 cm, where they collide).
TEST(MannDefaultTracking, TurningFeetKeepTheirSeparation) {
  for (const char* scaling : {"relative", "per_foot"}) {
    for (const char* joystick : {"left", "right"}) {
      const auto out = kTmp / "separation" / (std::string(scaling) + "_" + joystick);
      fs::create_directories(out);
      std::ofstream(out / "scaling.toml") << "[generation]\nfootstep_scaling = \"" << scaling << "\"\n";
      const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick " + joystick +
                              " --duration 20 --no-render --config " + (out / "scaling.toml").string() + " --out " +
                              out.string() + " > " + (out / "output.txt").string() + " 2>&1";
      ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
      const auto log = stylewalk::io::readLog(out / "log.csv");
      const auto at = [&](size_t k, const std::string& name) { return log.rows[k][static_cast<size_t>(log.column(name))]; };
      double closest = 1e9;
      int landings = 0;
      for (size_t k = 1; k < log.rows.size(); ++k) {
        for (int f = 0; f < 2; ++f) {
          const std::string me = f == 0 ? "l_" : "r_", other = f == 0 ? "r_" : "l_";
          if (at(k - 1, me + "contact") != 0 || at(k, me + "contact") != 1) continue;
          const double yaw = stylewalk::math::meanAngle(at(k, me + "step_yaw"), at(k, other + "step_yaw"));
          const double dx = at(k, me + "step_x") - at(k, other + "step_x");
          const double dy = at(k, me + "step_y") - at(k, other + "step_y");
          const double outward = (f == 0 ? 1 : -1) * (-std::sin(yaw) * dx + std::cos(yaw) * dy);
          closest = std::min(closest, outward);
          ++landings;
        }
      }
      EXPECT_GE(landings, 12) << scaling << " " << joystick;
      if (std::string(scaling) == "relative")
        EXPECT_GT(closest, 0.12) << joystick << ": measured 0.137-0.166 m";
      else
        EXPECT_LT(closest, 0.08) << joystick << ": measured 0.046-0.053 m";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, MannDefault, ::testing::Values("default.mann", "mann512.mann"),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           return i.param == "default.mann" ? std::string("Default256") : std::string("Mann512");
                         });

// A walking robot always has a foot on the ground: the plan never lifts one foot before the other has landed,
// even where the network lifts a foot early (random:2 did so at 46 s).
TEST(MannDefaultTracking, RandomCommandsNeverLiftBothFeet) {
  const auto out = kTmp / "flight";
  fs::create_directories(out);
  const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick random:2 --duration 50 --no-render --out " +
                          out.string() + " > " + (out / "output.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto log = stylewalk::io::readLog(out / "log.csv");
  const auto l = static_cast<size_t>(log.column("l_contact")), r = static_cast<size_t>(log.column("r_contact"));
  int lifts = 0;
  for (size_t k = 0; k < log.rows.size(); ++k) {
    EXPECT_TRUE(log.rows[k][l] == 1 || log.rows[k][r] == 1) << "both feet in the air at t = " << log.rows[k][0];
    if (k > 0 && log.rows[k - 1][l] == 1 && log.rows[k][l] == 0) ++lifts;
  }
  EXPECT_GE(lifts, 10);  // it walked
}

// Backward walking, which the default model never starts: the model trained with time-reversed forward clips
// (config/scenarios/backward.toml) walks backward at 0.75-1.25 of the training set's backward speed, from
// standing in `generate` and after 6 s forward in the closed loop (`walk --planner mann --adjust mpc`), without
// falling. Measured: 1.05 and 1.04.
TEST(MannReversedTracking, BackwardFollowsTheDataReference) {
  const auto scenario = fs::path(STYLEWALK_ROOT) / "config" / "scenarios" / "backward.toml";
  const auto out = kTmp / "backward";
  fs::create_directories(out);
  std::ofstream(out / "from_walk.toml") << "[[command]]\nt = 0\npreset = \"forward\"\n"
                                        << "[[command]]\nt = 6\npreset = \"backward\"\nramp = 1.0\n";
  const std::string generate = " generate --joystick backward --duration 20 --no-render";
  const std::string walk = " walk --planner mann --adjust mpc --duration 26 --joystick " + (out / "from_walk.toml").string();
  for (const auto& [name, args] : {std::pair{"generate", generate}, std::pair{"walk", walk}}) {
    const auto dir = out / name;
    const std::string cmd = std::string(STYLEWALK_BINARY) + args + " --config " + scenario.string() + " --out " +
                            dir.string() + " > " + (out / (std::string(name) + ".txt")).string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Json s = Json::parse(std::ifstream(dir / "summary.json"));
    const Json seg = s["tracking"]["segments"].back();
    EXPECT_EQ(seg["type"], "backward");
    EXPECT_GE(seg["velocity_ratio"].get<double>(), 0.75) << name << ": " << seg.dump();
    EXPECT_LE(seg["velocity_ratio"].get<double>(), 1.25) << name << ": " << seg.dump();
    EXPECT_GE(seg["steps"].get<int>(), 6) << name;
    EXPECT_FALSE(s.value("fell", false)) << name;
  }
}

// The shipped style-conditioned model walks the style asked for: in `generate`, normal, masculine and youthful
// walk forward (11-13 steps in 20 s; measured 0.160-0.182 m/s), youthful faster than masculine (0.182 vs 0.160);
// a style it lacks is an error that lists its styles.
TEST(MannStyles, TheShippedStylesWalkTheirOwnWay) {
  const auto model = fs::path(STYLEWALK_ROOT) / "models" / "mann" / "styles.mann";
  std::map<std::string, double> speed;
  for (const char* style : {"normal", "masculine", "youthful"}) {
    const auto out = kTmp / "styles" / style;
    fs::create_directories(out);
    const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick forward --duration 20 --no-render --model " +
                            model.string() + " --style " + style + " --out " + out.string() + " > " +
                            (out / "output.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Json s = Json::parse(std::ifstream(out / "summary.json"));
    EXPECT_EQ(s["style"], style);
    EXPECT_GE(s["steps"].get<int>(), 10) << style;
    speed[style] = s["tracking"]["segments"][0]["forward_velocity_mps"].get<double>();
  }
  EXPECT_GT(speed["youthful"], speed["masculine"] + 0.01);
  const auto out = kTmp / "styles" / "unknown";
  fs::create_directories(out);
  const std::string cmd = std::string(STYLEWALK_BINARY) + " generate --joystick forward --duration 1 --no-render --model " +
                          model.string() + " --style bouncy --out " + out.string() + " > " + (out / "output.txt").string() +
                          " 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  std::stringstream text;
  text << std::ifstream(out / "output.txt").rdbuf();
  EXPECT_NE(text.str().find("normal, active, elderly, exhausted, feminine, masculine, youthful"), std::string::npos) << text.str();
}

// A style change mid-walk blends in over 1 s: normal, then exhausted from 8 s, in closed loop (`walk --planner
// mann --adjust mpc`): no fall, both styles step, and the joint references move by no more per tick than in the
// walk's start (measured: 0.0080 rad with and without the change). The schedule records the styles.
TEST(MannStyles, AStyleChangeMidWalkIsSmooth) {
  const auto dir = kTmp / "style_change";
  fs::create_directories(dir);
  std::ofstream(dir / "schedule.toml") << "[[command]]\nt = 0\npreset = \"forward\"\nstyle = \"normal\"\n"
                                       << "[[command]]\nt = 8\npreset = \"forward\"\nstyle = \"exhausted\"\n";
  const auto model = fs::path(STYLEWALK_ROOT) / "models" / "mann" / "styles.mann";
  const std::string cmd = std::string(STYLEWALK_BINARY) + " walk --planner mann --adjust mpc --duration 22 --no-report --model " +
                          model.string() + " --joystick " + (dir / "schedule.toml").string() + " --out " + (dir / "run").string() +
                          " > " + (dir / "output.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const Json s = Json::parse(std::ifstream(dir / "run" / "summary.json"));
  EXPECT_FALSE(s["fell"].get<bool>());
  ASSERT_EQ(s["tracking"]["segments"].size(), 2u);
  for (const auto& seg : s["tracking"]["segments"]) EXPECT_GE(seg["steps"].get<int>(), 5);
  EXPECT_EQ(s["joystick_schedule"][1]["style"], "exhausted");
  EXPECT_LE(s["max_joint_reference_step"]["rad"].get<double>(), 0.01);
  // an unknown style in a schedule: an error before the walk, naming the schedule
  std::ofstream(dir / "bad.toml") << "[[command]]\nt = 0\npreset = \"forward\"\nstyle = \"bouncy\"\n";
  const std::string bad = std::string(STYLEWALK_BINARY) + " walk --planner mann --duration 2 --no-report --model " +
                          model.string() + " --joystick " + (dir / "bad.toml").string() + " --out " + (dir / "bad").string() +
                          " > " + (dir / "bad.txt").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  EXPECT_FALSE(fs::exists(dir / "bad" / "summary.json"));
}
