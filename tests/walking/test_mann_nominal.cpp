// The MANN as the walking stack's nominal plan (C2, C3): regenerated every delta_DNN from the merge index,
// merged so that the steps keep their indices and the past stays as it was.
#include <gtest/gtest.h>

#include <fstream>

#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/walking/MannNominal.hpp"

namespace sw = stylewalk;

namespace {
struct Fixture {
  sw::robot::MjModelPtr model = sw::robot::loadModel(sw::robot::defaultModelPath());
  sw::generation::SimplePlan standing = sw::generation::planFromStandingPosture({}, model);
};

// Every step of a foot ends before the next one starts.
void expectInTimeOrder(const sw::control::ContactSequence& seq) {
  for (size_t i = 1; i < seq.steps.size(); ++i) {
    EXPECT_LE(seq.steps[i - 1].t_off, seq.steps[i].t_on) << i;
    EXPECT_LT(seq.steps[i].t_on, seq.steps[i].t_off) << i;
  }
}
}  // namespace

TEST(MannNominal, RegeneratesEveryPeriodAndKeepsThePast) {
  Fixture f;
  sw::walking::MannPlannerParams p;  // the shipped model, forward, eta 3, T_MPC 50 ms
  sw::control::Plan plan;
  sw::walking::MannNominal nominal(p, f.model, f.standing.plan.posture, f.standing.start_base, plan);
  EXPECT_DOUBLE_EQ(nominal.period(), 0.3);
  EXPECT_TRUE(plan.postures.samples.empty());  // standing: the one posture
  EXPECT_EQ(plan.posture, f.standing.plan.posture);

  int updates = 0;
  for (double t = 0; t < 12; t += 0.05) {
    const sw::control::Plan before = plan;
    const bool updated = nominal.update(t, plan);
    EXPECT_EQ(updated, t >= p.start_time - 1e-9 && std::abs(std::remainder(t - p.start_time, 0.3)) < 1e-6) << t;
    if (!updated) continue;
    ++updates;
    // the new trajectory starts now and covers the NMPC horizon beyond the next regeneration
    EXPECT_NEAR(plan.centroidal.t0, t, 1e-9);
    EXPECT_GE(plan.centroidal.endTime(), t + 0.3 + 24 * 0.05 - 1e-9);
    EXPECT_EQ(plan.postures.samples.size(), plan.centroidal.samples.size());
    for (int foot = 0; foot < 2; ++foot) {
      const auto &now = plan.feet[foot].steps, &was = before.feet[foot].steps;
      expectInTimeOrder(plan.feet[foot]);
      // every step that had touched down keeps its index, position and touchdown time
      for (size_t i = 0; i < was.size(); ++i) {
        if (was[i].t_on > t) continue;
        ASSERT_LT(i, now.size());
        EXPECT_EQ(now[i].t_on, was[i].t_on);
        EXPECT_EQ(now[i].position, was[i].position);
      }
    }
  }
  EXPECT_EQ(updates, static_cast<int>((12 - p.start_time) / 0.3 - 1e-9) + 1);
  // the network walks: several touchdowns of each foot, forward
  for (int foot = 0; foot < 2; ++foot) {
    EXPECT_GE(plan.feet[foot].steps.size(), 4u);
    EXPECT_GT(plan.feet[foot].steps.back().position.x(), 0.5);
  }
  EXPECT_GT(nominal.baseAt(12).x() - f.standing.start_base.translation().x(), 0.5);
}

TEST(MannNominal, BadModelOrJoystickIsAnInputError) {
  Fixture f;
  sw::control::Plan plan;
  sw::walking::MannPlannerParams p;
  p.joystick = "sideways";
  EXPECT_THROW(sw::walking::MannNominal(p, f.model, f.standing.plan.posture, f.standing.start_base, plan),
               sw::io::InputError);
  p = {};
  p.model = std::filesystem::temp_directory_path() / "stylewalk_not_a_model.mann";
  std::ofstream(p.model) << "garbage\n";
  EXPECT_THROW(sw::walking::MannNominal(p, f.model, f.standing.plan.posture, f.standing.start_base, plan),
               sw::io::InputError);
}

// Standing after a stop, the network keeps its weight on one foot; the nominal CoM and ZMP move to the midpoint
// of the feet within planner.mann.standing_centre_time of the last touchdown.
TEST(MannNominal, StandingCentresTheComBetweenTheFeet) {
  Fixture f;
  sw::walking::MannPlannerParams p;
  p.joystick = "stop";
  sw::control::Plan plan;
  sw::walking::MannNominal nominal(p, f.model, f.standing.plan.posture, f.standing.start_base, plan);
  for (double t = 0; t <= 6 + 1e-9; t += 0.05) nominal.update(t, plan);
  const double t_end = plan.centroidal.endTime();
  const int l = plan.feet[0].activeAt(t_end), r = plan.feet[1].activeAt(t_end);
  ASSERT_GE(l, 0);
  ASSERT_GE(r, 0);
  const auto &left = plan.feet[0].steps[l], &right = plan.feet[1].steps[r];
  ASSERT_FALSE(std::isfinite(left.t_off));
  ASSERT_FALSE(std::isfinite(right.t_off));
  ASSERT_GT(t_end, std::max(left.t_on, right.t_on) + p.standing_centre_time);
  const Eigen::Vector2d mid = 0.5 * (left.position.head<2>() + right.position.head<2>());
  const auto end = plan.centroidal.at(t_end);
  EXPECT_LT((end.com.head<2>() - mid).norm(), 1e-9);
  EXPECT_LT((end.zmp - mid).norm(), 1e-9);
  EXPECT_LT(end.com_vel.head<2>().norm(), 1e-9);
  // and without it the network's own CoM, which is not there
  p.standing_centre_time = 0;
  sw::control::Plan own;
  sw::walking::MannNominal network(p, f.model, f.standing.plan.posture, f.standing.start_base, own);
  for (double t = 0; t <= 6 + 1e-9; t += 0.05) network.update(t, own);
  EXPECT_GT((own.centroidal.at(t_end).com.head<2>() - mid).norm(), 0.005);
}
