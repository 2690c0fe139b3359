#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "stylewalk/generation/CommandTracking.hpp"
#include "stylewalk/io/Config.hpp"

namespace gen = stylewalk::generation;

TEST(CommandTracking, SegmentsGiveVelocityYawRateLatenciesAndRatios) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_tracking_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "schedule.toml";
  {
    std::ofstream(file) << "[[command]]\nt = 0\npreset = \"left\"\n[[command]]\nt = 10\npreset = \"stop\"\n";
  }
  const auto schedule = gen::JoystickSchedule::parse(file.string());
  gen::TrackingParams p;
  p.settle_s = 2.0;
  p.spatial_scaling = 0.6;
  p.time_scaling = 3.0;
  p.reference = {{"motion_types", {{"turn_left", {{"forward_velocity_mps", 0.5}, {"yaw_rate_rad_s", 0.3}}}}}};
  const double t0 = 1.5;
  gen::CommandTracker tracker(schedule, t0, p);
  // a base walking on a circle at 0.08 m/s and 0.1 rad/s in its own frame, lifting a foot every 0.5 s from
  // 1 s after the command until the stop, the last touchdown 0.8 s after the stop command
  Eigen::Vector2d xy(0, 0);
  double yaw = 0;
  const double dt = 0.02;
  for (double t = 0; t < 20; t += dt) {
    const double tw = t - t0;
    const bool walking = tw >= 1.0 && tw < 10.8;
    bool left = true, right = true;
    if (walking) {
      const int phase = static_cast<int>(std::floor((tw - 1.0) / 0.5));
      (phase % 2 == 0 ? left : right) = std::fmod(tw - 1.0, 0.5) <= 0.1;  // 0.4 s swing after 0.1 s double support
    }
    tracker.add(t, xy, yaw, left, right);
    if (tw >= 0 && tw < 10) {
      xy += dt * 0.08 * Eigen::Vector2d(std::cos(yaw + 0.05 * dt), std::sin(yaw + 0.05 * dt));
      yaw += 0.1 * dt;
    }
  }
  const auto j = tracker.summary();
  const auto& seg = j["segments"];
  ASSERT_EQ(seg.size(), 2u);
  EXPECT_EQ(seg[0]["type"], "turn_left");
  EXPECT_NEAR(seg[0]["forward_velocity_mps"].get<double>(), 0.08, 1e-3);
  EXPECT_NEAR(seg[0]["lateral_velocity_mps"].get<double>(), 0.0, 1e-3);
  EXPECT_NEAR(seg[0]["yaw_rate_deg_s"].get<double>(), 0.1 * 180 / M_PI, 0.05);
  EXPECT_NEAR(seg[0]["measured_s"].get<double>(), 8.0, 0.05);  // the first 2 s left out
  EXPECT_NEAR(seg[0]["start_latency_s"].get<double>(), 1.1, 0.03);
  EXPECT_NEAR(seg[0]["steps"].get<int>(), 17, 1);  // a touchdown every 0.5 s from 1.5 s to 9.5 s after the command
  // the reference scaled by gamma / eta: 0.5 * 0.6 / 3 = 0.1 m/s, 0.3 / 3 rad/s
  EXPECT_NEAR(seg[0]["reference"]["forward_velocity_mps"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(seg[0]["velocity_ratio"].get<double>(), 0.8, 0.01);
  EXPECT_NEAR(seg[0]["yaw_rate_ratio"].get<double>(), 1.0, 0.01);
  EXPECT_EQ(seg[1]["type"], "stop");
  EXPECT_NEAR(seg[1]["t_s"].get<double>(), 10.0, 1e-12);
  EXPECT_NEAR(seg[1]["stop_latency_s"].get<double>(), 0.8, 0.03);
  EXPECT_TRUE(seg[1]["start_latency_s"].is_null());
}

TEST(CommandTracking, AStopThatNeverStandsHasNoStopLatency) {
  const gen::JoystickSchedule stop(gen::joystickPreset("stop"));
  gen::CommandTracker tracker(stop, 0.0, {});
  for (double t = 0; t < 5; t += 0.02) tracker.add(t, Eigen::Vector2d::Zero(), 0, true, std::fmod(t, 1.0) < 0.5);
  const auto seg = tracker.summary()["segments"][0];
  EXPECT_TRUE(seg["stop_latency_s"].is_null());
  EXPECT_FALSE(seg.contains("velocity_ratio"));  // no reference given
}

// A standing robot's lightly loaded foot crosses the force threshold every few samples: no lift-off and no step
// until it stays off the ground for min_lift_s (0.1 s).
TEST(CommandTracking, AFlickeringFootTakesNoStep) {
  const gen::JoystickSchedule stop(gen::joystickPreset("stop"));
  gen::CommandTracker tracker(stop, 0.0, {});
  for (double t = 0; t < 5; t += 0.002) {
    const bool flicker = t >= 2.5 && std::fmod(t, 0.03) < 0.015;  // 15 ms off, 15 ms on
    const bool swing = t >= 1.0 && t < 1.4;
    tracker.add(t, Eigen::Vector2d::Zero(), 0, !swing, !flicker);
  }
  const auto seg = tracker.summary()["segments"][0];
  EXPECT_EQ(seg["steps"].get<int>(), 1);
  EXPECT_NEAR(seg["stop_latency_s"].get<double>(), 1.4, 0.003);
}

TEST(CommandTracking, AMissingReferenceIsAnInputError) {
  EXPECT_THROW(gen::readCommandReference("/nonexistent/reference.json"), stylewalk::io::InputError);
  EXPECT_NO_THROW(gen::readCommandReference(gen::defaultCommandReferencePath()));
}
