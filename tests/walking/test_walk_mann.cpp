// Closed loop in MuJoCo with the network as the plan source (`walk --planner mann`): the shipped MANN from a
// forward joystick, regenerated every delta_DNN, adjusted by the NMPC, tracked by the control layer with the
// network's joints as the IK postural.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "stylewalk/io/Config.hpp"
#include "walk_run.hpp"

namespace sw = stylewalk;

TEST(WalkMann, MpcWalksForwardOnTheGeneratedPlanInTheNetworksPosture) {
  sw::walking::WalkingParams params;
  params.planner_kind = sw::walking::PlannerKind::Mann;
  params.adjust = sw::walking::AdjustMode::Mpc;
  params.mann.generator.spatial_scaling = 0.6;  // the paper's (mpc experiment)
  params.mann.duration = 20;
  params.control.ik.joint_weight = params.control.ik.arm_joint_weight = 10;  // config/scenarios/mann_walk.toml
  const auto s = sw::testing::walk(params, "stylewalk_walk_mann_mpc");
  EXPECT_EQ(s["planner"], "mann");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_GT(s["distance_m"].get<double>(), 1.0);
  EXPECT_GE(s["steps"].get<int>(), 8);
  EXPECT_EQ(s["ik_failures"], 0);
  EXPECT_EQ(s["joint_limit_violations"], 0);
  EXPECT_LT(s["final_base_error_m"].get<double>(), 0.25);  // where the network's base ended
  // regenerated every delta_DNN = 0.3 s from the start of walking
  EXPECT_EQ(s["mann"]["regenerations"].get<int>(), static_cast<int>((20 - params.mann.start_time) / 0.3) + 1);
  // the joint Kalman filters (shipped tuning) beat the finite differences of the noisy encoders (paper III-D)
  EXPECT_LT(s["joint_velocity_rmse_rad_s"]["ratio"].get<double>(), 0.7);  // measured 0.54
  // the upper body follows the network's posture (measured 0.01-0.08 rad; 0.03-0.36 with the default weights).
  // Not torso roll (0.15): the IK's chest-tilt task keeps the chest upright.
  ASSERT_EQ(s["postural_rmse_rad"].size(), 26u);
  for (const char* joint : {"torso_pitch", "torso_yaw", "neck_pitch", "neck_roll", "l_shoulder_pitch",
                            "r_shoulder_pitch", "l_shoulder_roll", "r_shoulder_roll", "l_elbow", "r_elbow"}) {
    EXPECT_LT(s["postural_rmse_rad"][joint].get<double>(), 0.15) << joint;
  }
}

// Walk + turn on the network's plan: the feet keep their separation (footsteps scaled relative to the other
// foot) and every shuffled step is a step, so the closed loop turns at the commanded rate without falling.
TEST(WalkMann, MpcTurnsLeftAndRightAtTheCommandedRate) {
  for (const char* joystick : {"left", "right"}) {
    sw::walking::WalkingParams params;
    params.planner_kind = sw::walking::PlannerKind::Mann;
    params.adjust = sw::walking::AdjustMode::Mpc;
    params.mann.joystick = joystick;
    params.mann.duration = 20;
    const auto s = sw::testing::walk(params, std::string("stylewalk_walk_mann_turn_") + joystick);
    EXPECT_FALSE(s["fell"].get<bool>()) << joystick;
    EXPECT_EQ(s["ik_failures"], 0) << joystick;
    const auto& seg = s["tracking"]["segments"][0];
    EXPECT_GE(seg["yaw_rate_ratio"].get<double>(), 0.75) << joystick << ": " << seg.dump();  // measured 0.88-1.0
    EXPECT_LE(seg["yaw_rate_ratio"].get<double>(), 1.25) << joystick << ": " << seg.dump();
    EXPECT_GE(seg["velocity_ratio"].get<double>(), 0.75) << joystick << ": " << seg.dump();
  }
}

// A minute of the seeded random joystick (forward, backward, turns, spot turns, stops) in both adjust modes: no
// fall, no IK failure, at most 1 % failed NMPC solves (the ten-minute runs are in docs/results.md).
TEST(WalkMann, RandomCommandsForAMinuteInBothModes) {
  const std::pair<sw::walking::AdjustMode, const char*> runs[] = {{sw::walking::AdjustMode::Mpc, "random:3"},
                                                                  {sw::walking::AdjustMode::Rhp, "random:7"}};
  for (const auto& [mode, joystick] : runs) {
    sw::walking::WalkingParams params;
    params.planner_kind = sw::walking::PlannerKind::Mann;
    params.adjust = mode;
    params.mann.joystick = joystick;
    params.mann.duration = 60;
    const std::string name = std::string("stylewalk_walk_mann_random_") + (mode == sw::walking::AdjustMode::Mpc ? "mpc" : "rhp");
    const auto s = sw::testing::walk(params, name);
    EXPECT_FALSE(s["fell"].get<bool>()) << name << " fell at " << s["fall_time_s"].dump();
    EXPECT_EQ(s["ik_failures"], 0) << name;
    const double solves = s["timing"]["adjustment"]["calls"].get<double>();
    EXPECT_GT(solves, 1000) << name;
    EXPECT_LE(s["solver_failures"].get<double>(), 0.01 * solves) << name;
    EXPECT_GE(s["joystick_schedule"].size(), 5u) << name << ": the schedule has several commands";
  }
}

namespace {
// config/scenarios/long_walks.toml (the style-conditioned network in its normal style and the keys the file
// documents) on a random schedule: no fall, no IK failure, no failed solve
nlohmann::json walkTheLongWalksScenario(sw::walking::AdjustMode mode, const char* joystick, double duration,
                                        const char* name) {
  auto c = sw::io::Config::fromFile(std::filesystem::path(STYLEWALK_ROOT) / "config" / "scenarios" / "long_walks.toml");
  sw::walking::WalkingParams params = sw::walking::WalkingParams::fromConfig(c);
  params.planner_kind = sw::walking::PlannerKind::Mann;
  params.adjust = mode;
  params.mann.joystick = joystick;
  params.mann.duration = duration;
  const auto s = sw::testing::walk(params, name, 50);
  EXPECT_FALSE(s["fell"].get<bool>()) << "fell at " << s["fall_time_s"].dump();
  EXPECT_EQ(s["ik_failures"], 0);
  EXPECT_EQ(s["solver_failures"], 0);
  EXPECT_GT(s["contact_gate"]["early_touchdowns"].get<int>(), 0) << s["contact_gate"].dump();  // the scenario's early touchdowns
  EXPECT_GE(s["steps"].get<double>(), duration / 3);
  return s;
}
}  // namespace

// The defaults fall on random:2 at 23.6 s in mpc; the scenario with the authors' step-adjustment box (+-1 cm along
// the foot) fell at 554.6 s, where its +-5 cm box moves a landing to the box's corner (docs/results.md).
TEST(WalkMann, TheLongWalksScenarioWalksARandomScheduleTheDefaultsFallOn) {
  const auto s = walkTheLongWalksScenario(sw::walking::AdjustMode::Mpc, "random:2", 570, "stylewalk_walk_mann_long_walks");
  // further than the default box lets a landing move (5 cm outward, 1 cm along the foot)
  EXPECT_GT(s["max_step_adjustment_m"].get<double>(), std::hypot(0.05, 0.01)) << s["max_step_adjustment_at"].dump();
}

// rhp on random:1 past 187.7 s, where the scenario fell with the NMPC's vertices at 0.09 x 0.035 m and the
// default forward speed (a backward command the network shuffles on; the defaults fall at 57.3 s).
TEST(WalkMann, TheLongWalksScenarioWalksRhpPastWhereLargerNmpcVerticesFell) {
  walkTheLongWalksScenario(sw::walking::AdjustMode::Rhp, "random:1", 200, "stylewalk_walk_mann_long_walks_rhp");
}
