// Closed loop in MuJoCo: the lateral chest push (68 N, 0.2 s) early in a left swing, towards the swing
// foot, and what the NMPC does with it. With `angular_momentum_weight = 50` (README "Trajectory adjustment") it
// moves the next landing of the pushed side outward; with its boxes shrunk to zero it cannot. The robot still
// falls 1.5-4 s after the push in both cases (README), so the runs stop at the landing and only assert up to it.
#include <gtest/gtest.h>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace {
constexpr double kPushTime = 8.75, kPushForce = 68, kPushDuration = 0.2;  // s, N, s: pushed to the left

// The adjusted minus the nominal lateral position of the left foot's next landing after the push, m (+ = outward).
double outwardLandingShift(sw::walking::WalkingParams params, const std::string& name) {
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  sw::sim::Plant plant(model, sw::sim::PlantParams{});
  sw::walking::Walking walker(model, params, plant.params().control_dt);
  const auto& steps = walker.plan().plan.feet[sw::control::kLeft].steps;
  const int next = walker.plan().plan.feet[sw::control::kLeft].nextAfter(kPushTime);
  EXPECT_GE(next, 0);
  if (next < 0) return 0;
  const double t_on = steps[next].t_on;
  EXPECT_LT(t_on, kPushTime + 0.8);  // the push falls into this swing
  sw::walking::RunOptions o;
  o.command = "walk";
  o.duration_s = t_on + 0.05;
  o.pushes = {{kPushTime, kPushForce, kPushDuration, 90.0, "chest"}};
  o.out = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(o.out);
  const auto s = sw::walking::run(plant, walker, o);
  EXPECT_FALSE(s["fell"].get<bool>());  // not before the landing
  EXPECT_TRUE(s["pushes"][0]["applied"].get<bool>());
  const auto log = sw::io::readLog(o.out / "log.csv");
  const int t = log.column("t"), y = log.column("l_foot_des_y");
  for (const auto& row : log.rows)  // the swing target at touchdown is the landing
    if (row[t] >= t_on - 1e-9) return row[y] - steps[next].position.y();
  ADD_FAILURE() << "the log ends before the landing";
  return 0;
}
}  // namespace

TEST(WalkPush, WithExpensiveAngularMomentumTheNmpcStepsOutward) {
  sw::walking::WalkingParams params;
  params.adjust = sw::walking::AdjustMode::Rhp;
  params.mpc.angular_momentum_weight = 50;
  // the walk runs straight along +x here, so outward for the left foot is +y; the box allows 5 cm
  const double shift = outwardLandingShift(params, "stylewalk_push_rhp");
  EXPECT_GT(shift, 0.04);
  EXPECT_LT(shift, 0.05 + 1e-6);
  // the same push with the boxes shrunk to zero: the landing cannot move
  params.mpc.box_x = params.mpc.box_y_outward = Eigen::Vector2d::Zero();
  EXPECT_LT(std::abs(outwardLandingShift(params, "stylewalk_push_rhp_box0")), 1e-6);
}
