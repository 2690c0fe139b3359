// Closed loop in MuJoCo: the trajectory control layer walks the model-based plan (forward, 90 deg turn,
// lateral steps, stop) under position control with noisy sensors.
#include <gtest/gtest.h>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/math/SO3.hpp"
#include "walk_run.hpp"

namespace sw = stylewalk;

namespace {
// An NMPC walk of the whole plan, undisturbed: no fall, no solver failure, steps within 1 cm of the nominal.
void expectUndisturbedAdjustedWalk(const nlohmann::json& s, const std::string& mode) {
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_EQ(s["solver_failures"], 0);
  EXPECT_LT(s["max_step_adjustment_m"].get<double>(), 0.01);
  EXPECT_LT(s["final_base_error_m"].get<double>(), 0.10);
  EXPECT_EQ(s["adjust"], mode);
}
}  // namespace

TEST(Walk, ScriptedPlanForwardTurnLateralStop) {
  const sw::walking::WalkingParams params;
  const auto s = sw::testing::walk(params, "stylewalk_walk");

  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_LT(s["final_base_error_m"].get<double>(), 0.10);
  EXPECT_LT(s["max_stance_slip_m"].get<double>(), 0.005);
  EXPECT_EQ(s["joint_limit_violations"], 0);
  EXPECT_EQ(s["ik_failures"], 0);

  const auto log = sw::io::readLog(std::filesystem::temp_directory_path() / "stylewalk_walk" / "log.csv");
  const int t = log.column("t"), x = log.column("base_x"), y = log.column("base_y");
  const int qw = log.column("base_qw");
  auto row = [&](double time) { return log.rows.at(static_cast<size_t>(std::lround(time / 0.002)) - 1); };
  auto yaw = [&](const std::vector<double>& r) {
    return sw::math::yawOf(Eigen::Quaterniond(r[qw], r[qw + 1], r[qw + 2], r[qw + 3]).toRotationMatrix());
  };
  const auto& p = params.planner;
  const double period = p.swing_time + p.double_support_time;
  // >= 20 forward steps at >= 0.15 m/s
  ASSERT_GE(p.forward_steps, 20);
  const double t0 = p.initial_wait, t1 = t0 + p.forward_steps * period;
  EXPECT_GE((row(t1)[x] - row(t0)[x]) / (t1 - t0), 0.15);
  EXPECT_LT(std::abs(row(t1)[y] - row(t0)[y]), 0.05);
  // the 90 deg turn to the left
  EXPECT_NEAR(sw::math::wrapAngle(yaw(log.rows.back()) - yaw(row(t0))), M_PI / 2, 5 * M_PI / 180);
  // 5 lateral steps to the robot's left, i.e. along -x after the turn (0.05 m each)
  ASSERT_GE(p.lateral_steps, 5);
  const double t_lateral = log.rows.back()[t] - p.final_wait - 2 * p.lateral_steps * period;
  EXPECT_LT(row(t_lateral)[x] - log.rows.back()[x] - p.lateral_steps * p.lateral_step, 0.03);
  EXPECT_GT(row(t_lateral)[x] - log.rows.back()[x], 0.8 * p.lateral_steps * p.lateral_step);
}

// The NMPC as a receding-horizon planner on the model-based plan, undisturbed: it walks the whole plan and
// leaves the steps where they were planned.
TEST(Walk, RecedingHorizonPlannerKeepsTheNominalStepsUndisturbed) {
  sw::walking::WalkingParams params;
  params.adjust = sw::walking::AdjustMode::Rhp;
  const auto s = sw::testing::walk(params, "stylewalk_walk_rhp");
  expectUndisturbedAdjustedWalk(s, "rhp");
  EXPECT_GT(s["timing"]["adjustment"]["calls"].get<int>(), 600);
}

// The NMPC in mpc mode (measured CoM position fed back), undisturbed: it walks the whole plan.
TEST(Walk, MpcWithMeasuredComWalksThePlanUndisturbed) {
  sw::walking::WalkingParams params;
  params.adjust = sw::walking::AdjustMode::Mpc;
  const auto s = sw::testing::walk(params, "stylewalk_walk_mpc");
  expectUndisturbedAdjustedWalk(s, "mpc");
}

// A solver failure inside the controller (iteration limit 0 for half a second, 10 solves) keeps the shifted
// previous plan: the robot walks on, and the failures are counted.
TEST(Walk, InjectedSolverFailuresKeepThePreviousPlan) {
  sw::walking::WalkingParams params;
  params.adjust = sw::walking::AdjustMode::Rhp;
  params.inject_failures_from = 5.0;  // mid-walk: single and double support
  params.inject_failures_for = 0.5;
  params.planner.forward_steps = 8, params.planner.lateral_steps = 0, params.planner.turn_angle = 0;
  const auto s = sw::testing::walk(params, "stylewalk_walk_failures");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_GE(s["solver_failures"].get<int>(), 10);
  EXPECT_LE(s["solver_failures"].get<int>(), 11);
  EXPECT_LT(s["max_step_adjustment_m"].get<double>(), 0.01);
  EXPECT_LT(s["final_base_error_m"].get<double>(), 0.10);
  // the log counts them where they happen: none before the injection, all of them by its end (+ one period)
  const auto log = sw::io::readLog(std::filesystem::temp_directory_path() / "stylewalk_walk_failures" / "log.csv");
  const int t = log.column("t"), n = log.column("mpc_failed_solves");
  for (const auto& r : log.rows) {
    if (r[t] < 5.0) {
      EXPECT_EQ(r[n], 0) << r[t];
    } else if (r[t] > 5.6) {
      EXPECT_EQ(r[n], s["solver_failures"].get<double>()) << r[t];
    }
  }
}
