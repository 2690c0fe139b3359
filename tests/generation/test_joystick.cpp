#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "stylewalk/generation/Joystick.hpp"

namespace gen = stylewalk::generation;
namespace io = stylewalk::io;

TEST(Joystick, ForwardIsAStraightBezierAtTheAuthorsSpeed) {
  const gen::JoystickParams p;
  const auto d = gen::desiredTrajectory(p, gen::joystickPreset("forward"));
  double x = 0;
  for (int i = 0; i < gen::kFuturePoints; ++i) {
    EXPECT_GT(d.position[i].x(), x);
    EXPECT_DOUBLE_EQ(d.position[i].y(), 0.0);
    EXPECT_NEAR(d.velocity[i].norm(), p.base_vel_norm, 1e-12);
    EXPECT_NEAR(d.facing[i].x(), 1.0, 1e-12);
    x = d.position[i].x();
  }
  // end point motion * scaling * forward axis = 1 * 0.4 * 3
  EXPECT_NEAR(d.position.back().x(), 1.2, 1e-12);
  // quadratic Bezier through the control point 0.4 * min(3, 1): at t = 1/2, 2 (1/2)(1/2) 0.4 + 1/4 1.2
  EXPECT_NEAR(d.position[2].x(), 0.5, 1e-12);
}

TEST(Joystick, FacingIsClampedAndInterpolatedBackToAhead) {
  const gen::JoystickParams p;
  const auto left = gen::desiredTrajectory(p, gen::joystickPreset("left"));
  // walking forward: at most 0.20 rad; point i is 1 - (i+1)/6 of the way from the clamped direction to (1, 0)
  const Eigen::Vector2d clamped(std::cos(p.max_facing_angle_forward), std::sin(p.max_facing_angle_forward));
  EXPECT_NEAR((left.facing[0] - (5.0 / 6 * clamped + 1.0 / 6 * Eigen::Vector2d::UnitX())).norm(), 0, 1e-12);
  EXPECT_NEAR((left.facing.back() - Eigen::Vector2d::UnitX()).norm(), 0, 1e-12);
  const auto right = gen::desiredTrajectory(p, gen::joystickPreset("right"));
  EXPECT_NEAR(right.facing[0].y(), -left.facing[0].y(), 1e-12);
  EXPECT_GT(left.facing[0].y(), 0.0);
  // backward: motion x < threshold -> the backward limit, and the curve goes backwards
  gen::JoystickInput back = gen::joystickPreset("backward");
  back.facing = {0, 1};
  const auto b = gen::desiredTrajectory(p, back);
  EXPECT_NEAR(std::atan2(b.facing[0].y(), b.facing[0].x()),
              std::atan2(5.0 / 6 * std::sin(0.10), 5.0 / 6 * std::cos(0.10) + 1.0 / 6), 1e-9);
  EXPECT_NEAR(b.position.back().x(), -1 * 0.4 * 0.8, 1e-12);
}

TEST(Joystick, StopWantsToStayStraight) {
  const auto d = gen::desiredTrajectory(gen::JoystickParams{}, gen::joystickPreset("stop"));
  for (int i = 0; i < gen::kFuturePoints; ++i) {
    EXPECT_EQ(d.position[i], Eigen::Vector2d::Zero());
    EXPECT_EQ(d.velocity[i], Eigen::Vector2d::Zero());
    EXPECT_EQ(d.facing[i], Eigen::Vector2d::UnitX());
  }
}

TEST(Joystick, ScheduleFileAndItsErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_joystick_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const auto good = write("good.toml",
                          "[[command]]\nt = 1.0\npreset = \"forward\"\n[[command]]\nt = 5\nmotion = [0.0, 1.0]\n"
                          "facing = [1.0, 0.5]\n");
  const auto s = gen::JoystickSchedule::parse(good);
  EXPECT_EQ(s.at(0.5), gen::joystickPreset("stop"));  // before the first command: stopped
  EXPECT_EQ(s.at(1.0), gen::joystickPreset("forward"));
  EXPECT_EQ(s.at(7.0).motion, Eigen::Vector2d(0, 1));
  EXPECT_EQ(gen::JoystickSchedule::parse("left").at(3), gen::joystickPreset("left"));
  for (const auto& bad : {write("syntax.toml", "[[command]\n"), write("empty.toml", "x = 1\n"),
                          write("order.toml", "[[command]]\nt = 2\npreset = \"stop\"\n[[command]]\nt = 1\npreset = \"stop\"\n"),
                          write("preset.toml", "[[command]]\nt = 0\npreset = \"fly\"\n"),
                          write("key.toml", "[[command]]\nt = 0\nmotoin = [1, 0]\n")}) {
    try {
      gen::JoystickSchedule::parse(bad);
      ADD_FAILURE() << bad;
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(gen::JoystickSchedule::parse("nowhere.toml"), io::InputError);
}
