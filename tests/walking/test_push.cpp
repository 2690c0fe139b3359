// Closed loop in MuJoCo: the paper's lateral chest push (68 N, 0.2 s) early in a left swing of the scripted walk,
// towards the swing foot, in both NMPC modes. With the defaults the robot survives it and the next landing of the
// pushed side moves outward. With the boxes shrunk to zero the landing cannot move, and the test records whether
// the robot falls and the largest push of the ladder 68, 50, 30 N it survives (docs/design/trajectory-adjustment.md:
// the push tally over 18 pushes).
#include <gtest/gtest.h>

#include <iostream>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace stylewalk::walking {
void PrintTo(AdjustMode m, std::ostream* os) { *os << adjustModeName(m); }  // readable test names
}  // namespace stylewalk::walking

namespace {
constexpr double kPushTime = 8.75, kPushDuration = 0.2;  // s: pushed to the left
constexpr double kObserved = 5.25;                        // s after the push (the tally's 14 s)

struct PushOutcome {
  bool fell = false;
  double outward_shift = 0;  // the adjusted minus the nominal y of the left foot's next landing, m (+ = outward)
};

PushOutcome push(sw::walking::WalkingParams params, double force, const std::string& name) {
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  sw::sim::Plant plant(model, sw::sim::PlantParams{});
  sw::walking::Walking walker(model, params, plant.params().control_dt);
  const auto& steps = walker.nominal().feet[sw::control::kLeft].steps;
  const int next = walker.nominal().feet[sw::control::kLeft].nextAfter(kPushTime);
  EXPECT_GE(next, 0);
  if (next < 0) return {};
  const double t_on = steps[next].t_on;
  EXPECT_LT(t_on, kPushTime + 0.8);  // the push falls into this swing
  sw::walking::RunOptions o;
  o.command = "walk";
  o.duration_s = kPushTime + kObserved;
  o.pushes = {{kPushTime, force, kPushDuration, 90.0, "chest"}};
  o.out = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(o.out);
  const auto s = sw::walking::run(plant, walker, o);
  EXPECT_TRUE(s["pushes"][0]["applied"].get<bool>());
  PushOutcome out{s["fell"].get<bool>(), 0};
  const auto log = sw::io::readLog(o.out / "log.csv");
  const int t = log.column("t"), y = log.column("l_foot_des_y");
  for (const auto& row : log.rows)  // the swing target at touchdown is the landing
    if (row[t] >= t_on - 1e-9) {
      out.outward_shift = row[y] - steps[next].position.y();
      // summary.json's next_step says the same: the left landing moved that far along the push (+y)
      const auto& step = s["pushes"][0]["next_step"];
      EXPECT_EQ(step["foot"], "left");
      EXPECT_NEAR(step["towards_push_m"].get<double>(), out.outward_shift, 3e-3);
      return out;
    }
  ADD_FAILURE() << "the log ends before the landing";
  return out;
}

class WalkPush : public ::testing::TestWithParam<sw::walking::AdjustMode> {
 protected:
  sw::walking::WalkingParams params() const {
    sw::walking::WalkingParams p;
    p.adjust = GetParam();
    return p;
  }
  std::string name(const std::string& what) const {
    return "stylewalk_push_" + what + "_" + sw::walking::adjustModeName(GetParam());
  }
};
}  // namespace

// The walk runs straight along +x here, so outward for the left foot is +y; the box allows 5 cm.
TEST_P(WalkPush, A68NChestPushIsSurvivedWithTheNextLandingOutward) {
  const auto o = push(params(), 68, name("68N"));
  RecordProperty("outward_shift_m", std::to_string(o.outward_shift));
  std::cout << "68 N: next landing " << o.outward_shift * 100 << " cm outward, " << (o.fell ? "fell" : "survived")
            << "\n";
  EXPECT_FALSE(o.fell);
  EXPECT_GT(o.outward_shift, 0.02);
  EXPECT_LT(o.outward_shift, 0.05 + 1e-6);
}

TEST_P(WalkPush, WithoutStepAdjustmentTheLandingStaysAndTheLargestSurvivedPushIsRecorded) {
  auto p = params();
  p.mpc.box_x = p.mpc.box_y_outward = Eigen::Vector2d::Zero();
  double largest = 0;
  for (const double force : {68.0, 50.0, 30.0}) {
    const auto o = push(p, force, name("box0_" + std::to_string(static_cast<int>(force)) + "N"));
    EXPECT_LT(std::abs(o.outward_shift), 1e-6);
    if (force == 68.0) RecordProperty("fell_at_68N_without_step_adjustment", o.fell ? "true" : "false");
    if (!o.fell) {
      largest = force;
      break;
    }
  }
  RecordProperty("largest_push_survived_without_step_adjustment_N", std::to_string(static_cast<int>(largest)));
  std::cout << "boxes 0: the largest push survived of 68, 50, 30 N: " << largest << " N\n";
}

INSTANTIATE_TEST_SUITE_P(Modes, WalkPush,
                         ::testing::Values(sw::walking::AdjustMode::Mpc, sw::walking::AdjustMode::Rhp),
                         [](const auto& info) { return std::string(sw::walking::adjustModeName(info.param)); });

namespace {
// The scripted walk pushed on the chest for 0.2 s at t, observed 10 s after; the summary.
nlohmann::json pushedWalk(const sw::walking::WalkingParams& params, double t, double force, double dir_deg,
                          const std::string& name) {
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  sw::sim::Plant plant(model, sw::sim::PlantParams{});
  sw::walking::Walking walker(model, params, plant.params().control_dt);
  sw::walking::RunOptions o;
  o.command = "walk";
  o.duration_s = t + 10;
  if (force > 0) o.pushes = {{t, force, kPushDuration, dir_deg, "chest"}};
  o.out = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(o.out);
  return sw::walking::run(plant, walker, o);
}

sw::walking::WalkingParams fullFeedback(double filter_time) {
  sw::walking::WalkingParams p;
  p.adjust = sw::walking::AdjustMode::Mpc;
  p.feedback_gain = Eigen::Vector3d::Ones();
  p.feedback_filter_time = {0, filter_time, filter_time};
  return p;
}
}  // namespace

// The paper's closed loop: mpc fed back the measured CoM position, velocity and angular momentum (gains 1, 1, 1).
// With the raw innovation and without foot roll damping the scripted walk falls undisturbed (the robot's
// within-step velocity and leg angular momentum, which the centroidal model lacks, roll the stance foot onto its
// edge); the roll damping (default) keeps it walking. With the innovation low-passed at 0.8 s it walks, and holds a
// 68 N lateral chest push at 6 s that the CoM position feedback alone (the default) does not.
TEST(WalkFeedback, FullStateFeedbackNeedsTheFilteredInnovationAndHoldsALateralPush) {
  auto stiff = fullFeedback(0);
  stiff.control.admittance.torque_gain = 0;
  EXPECT_TRUE(pushedWalk(stiff, 6, 0, 0, "stylewalk_feedback_raw_stiff")["fell"].get<bool>());
  EXPECT_FALSE(pushedWalk(fullFeedback(0), 6, 0, 0, "stylewalk_feedback_raw")["fell"].get<bool>());
  const auto filtered = pushedWalk(fullFeedback(0.8), 6, 68, 90, "stylewalk_feedback_filtered_68N");
  EXPECT_FALSE(filtered["fell"].get<bool>());
  EXPECT_TRUE(filtered["pushes"][0]["survived"].get<bool>());
  EXPECT_EQ(filtered["solver_failures"], 0);
  sw::walking::WalkingParams position_only;
  position_only.adjust = sw::walking::AdjustMode::Mpc;
  const auto position = pushedWalk(position_only, 6, 68, 90, "stylewalk_feedback_position_68N");
  EXPECT_TRUE(position["fell"].get<bool>());
}
