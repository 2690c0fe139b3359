// Closed loop in MuJoCo: the robot stands in its initial walking posture, and survives a lateral push.
#include <gtest/gtest.h>

#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Stand.hpp"

namespace sw = stylewalk;

namespace {
nlohmann::json stand(const std::string& name, std::vector<sw::sim::Push> pushes, double duration) {
  sw::sim::Plant plant(sw::robot::loadModel(sw::robot::defaultModelPath()), sw::sim::PlantParams{});
  sw::walking::StandController c(sw::robot::initialPosture());
  sw::walking::RunOptions o;
  o.command = "stand";
  o.duration_s = duration;
  o.pushes = std::move(pushes);
  o.out = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(o.out);
  return sw::walking::run(plant, c, o);
}
}  // namespace

TEST(Stand, HoldsThePostureForTenSeconds) {
  const auto s = stand("stylewalk_stand", {}, 10.0);
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_NEAR(s["sim_time_s"].get<double>(), 10.0, 1e-6);
  EXPECT_LT(s["max_com_drift_xy_m"].get<double>(), 0.01);
  EXPECT_EQ(s["min_foot_contacts"]["left"], 4);
  EXPECT_EQ(s["min_foot_contacts"]["right"], 4);
  EXPECT_EQ(s["timing"]["control"]["calls"], 5000);
  // the log has one row per control tick and every documented column
  const auto log = sw::io::readLog(std::filesystem::temp_directory_path() / "stylewalk_stand" / "log.csv");
  EXPECT_EQ(log.rows.size(), 5000u);
  for (const char* c : {"t", "base_qz", "s_l_knee", "sref_r_elbow", "com_z", "l_contact_fz", "r_foot_ft_tz", "push_fy"})
    EXPECT_NO_THROW(log.column(c)) << c;
}

TEST(Stand, SurvivesA30NLateralPushOnTheChest) {
  const auto s = stand("stylewalk_stand_push", {{2.0, 30.0, 0.1, 90.0, "chest"}}, 6.0);
  EXPECT_FALSE(s["fell"].get<bool>());
  ASSERT_EQ(s["pushes"].size(), 1u);
  EXPECT_TRUE(s["pushes"][0]["survived"].get<bool>());
  // judged at the run's end (6 s), which comes before 10 s after the push
  EXPECT_NEAR(s["pushes"][0]["observed_after_s"].get<double>(), 3.9, 1e-9);
}

TEST(Stand, AFallIsAResultNotAnError) {
  const auto s = stand("stylewalk_stand_fall", {{0.5, 400.0, 0.3, 0.0, "chest"}}, 5.0);
  EXPECT_TRUE(s["fell"].get<bool>());
  EXPECT_FALSE(s["pushes"][0]["survived"].get<bool>());
  EXPECT_LT(s["sim_time_s"].get<double>(), 5.0);  // stops one second after the fall
}
