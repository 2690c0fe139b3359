#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "stylewalk/generation/Joystick.hpp"

namespace gen = stylewalk::generation;
namespace io = stylewalk::io;

gen::JoystickParams authors() {
  gen::JoystickParams p;
  p.builder = gen::JoystickBuilder::Authors;
  return p;
}

TEST(Joystick, ForwardIsAStraightBezierAtTheAuthorsSpeed) {
  const gen::JoystickParams p = authors();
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
  const gen::JoystickParams p = authors();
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
  for (const auto& p : {authors(), gen::JoystickParams{}}) {
    const auto d = gen::desiredTrajectory(p, gen::joystickPreset("stop"));
    for (int i = 0; i < gen::kFuturePoints; ++i) {
      EXPECT_EQ(d.position[i], Eigen::Vector2d::Zero());
      EXPECT_EQ(d.velocity[i], Eigen::Vector2d::Zero());
      EXPECT_EQ(d.facing[i], Eigen::Vector2d::UnitX());
    }
  }
}

TEST(Joystick, TheDataBuilderWalksAnArcAtTheDataSpeedAndYawRate) {
  const gen::JoystickParams p;  // the data builder
  const auto f = gen::desiredTrajectory(p, gen::joystickPreset("forward"));
  for (int i = 0; i < gen::kFuturePoints; ++i) {  // 0.2 s apart at forward_speed, facing ahead
    EXPECT_NEAR(f.position[i].x(), p.forward_speed * 0.2 * (i + 1), 1e-12);
    EXPECT_NEAR(f.velocity[i].x(), p.forward_speed, 1e-12);
    EXPECT_EQ(f.facing[i], Eigen::Vector2d::UnitX());
  }
  const auto b = gen::desiredTrajectory(p, gen::joystickPreset("backward"));
  EXPECT_NEAR(b.position.back().x(), -p.backward_speed * 1.2, 1e-12);
  // turning left: the facing grows steadily (as in the walk + turn clips), the path bends left, the
  // velocities keep the speed and turn with the facing
  const auto l = gen::desiredTrajectory(p, gen::joystickPreset("left"));
  for (int i = 0; i < gen::kFuturePoints; ++i) {
    const double t = 0.2 * (i + 1);
    EXPECT_NEAR(std::atan2(l.facing[i].y(), l.facing[i].x()), p.turn_yaw_rate * t, 1e-12);
    EXPECT_NEAR(l.velocity[i].norm(), p.forward_speed, 1e-12);
    EXPECT_NEAR(std::atan2(l.velocity[i].y(), l.velocity[i].x()), p.turn_yaw_rate * t, 1e-12);
    EXPECT_GT(l.position[i].y(), 0.0);
    // on the circle of radius v / w through the origin, centred on the left
    const double r = p.forward_speed / p.turn_yaw_rate;
    EXPECT_NEAR((l.position[i] - Eigen::Vector2d(0, r)).norm(), r, 1e-9);
  }
  const auto r = gen::desiredTrajectory(p, gen::joystickPreset("right"));
  EXPECT_NEAR(r.position.back().y(), -l.position.back().y(), 1e-12);
  // on the spot: the facing turns at the spot yaw rate, walking at spot_speed (a tight circle: the network has
  // no clip that turns on the spot, and without the walk it turns its base but not its feet)
  const auto s = gen::desiredTrajectory(p, gen::joystickPreset("spot-left"));
  EXPECT_NEAR(std::atan2(s.facing.back().y(), s.facing.back().x()), p.spot_yaw_rate * 1.2, 1e-12);
  EXPECT_NEAR(s.velocity.front().norm(), p.spot_speed, 1e-12);
  EXPECT_NEAR((s.position.back() - Eigen::Vector2d(0, p.spot_speed / p.spot_yaw_rate)).norm(),
              p.spot_speed / p.spot_yaw_rate, 1e-9);
  gen::JoystickParams still = p;
  still.spot_speed = 0;  // the base stays
  EXPECT_EQ(gen::desiredTrajectory(still, gen::joystickPreset("spot-left")).position.back(), Eigen::Vector2d::Zero());
  // half the deflection, half the speed; a facing 45 deg aside, half the yaw rate
  gen::JoystickInput half;
  half.motion = {0.5, 0};
  half.facing = {1, 1};
  const auto h = gen::desiredTrajectory(p, half);
  EXPECT_NEAR(h.velocity[0].norm(), 0.5 * p.forward_speed, 1e-12);
  EXPECT_NEAR(std::atan2(h.facing[0].y(), h.facing[0].x()), 0.5 * p.turn_yaw_rate * 0.2, 1e-12);
  // turn_speed: the walk + turn's own speed with the facing 90 deg aside, halfway at 45 deg; forward keeps its own
  gen::JoystickParams turning = p;
  turning.turn_speed = 0.4;
  EXPECT_NEAR(gen::desiredTrajectory(turning, gen::joystickPreset("left")).velocity[0].norm(), 0.4, 1e-12);
  EXPECT_NEAR(gen::desiredTrajectory(turning, half).velocity[0].norm(), 0.5 * (p.forward_speed + 0.4) / 2, 1e-12);
  EXPECT_NEAR(gen::desiredTrajectory(turning, gen::joystickPreset("forward")).velocity[0].norm(), p.forward_speed, 1e-12);
}

TEST(Joystick, MotionTypes) {
  EXPECT_EQ(gen::motionType(gen::joystickPreset("forward")), "forward");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("backward")), "backward");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("left")), "turn_left");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("right")), "turn_right");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("spot-left")), "spot_left");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("spot-right")), "spot_right");
  EXPECT_EQ(gen::motionType(gen::joystickPreset("stop")), "stop");
  gen::JoystickInput side;
  side.motion = {0.1, 1};
  EXPECT_EQ(gen::motionType(side), "lateral");
}

TEST(Joystick, RandomSchedulesAreSeededSegmentsWithRamps) {
  const auto a = gen::JoystickSchedule::parse("random:7"), b = gen::JoystickSchedule::parse("random:7");
  const auto c = gen::JoystickSchedule::parse("random:8");
  EXPECT_EQ(a.toJson(600), b.toJson(600));
  EXPECT_NE(a.toJson(600), c.toJson(600));
  std::set<std::string> types;
  const auto& k = a.commands();
  ASSERT_GT(k.size(), 60u);  // 2-10 s segments over 600 s and more
  for (size_t i = 0; i < k.size(); ++i) {
    types.insert(gen::motionType(k[i].input));
    if (i == 0) continue;
    EXPECT_GE(k[i].t - k[i - 1].t, 2.0 - 1e-9);
    EXPECT_LE(k[i].t - k[i - 1].t, 10.0 + 1e-9);
    EXPECT_GE(k[i].ramp, 0.5);
    EXPECT_LE(k[i].ramp, 1.0);
    EXPECT_NE(k[i].input, k[i - 1].input);
  }
  EXPECT_EQ(types.size(), 7u);  // every kind of command
  // within a ramp the input goes from one command to the next: motion linearly, facing by its angle
  const auto angle = [](const Eigen::Vector2d& f) { return f.isZero() ? 0.0 : std::atan2(f.y(), f.x()); };
  for (size_t i = 1; i < 10; ++i) {
    const auto mid = a.at(k[i].t + 0.5 * k[i].ramp);
    EXPECT_NEAR((mid.motion - 0.5 * (k[i - 1].input.motion + k[i].input.motion)).norm(), 0, 1e-9);
    EXPECT_NEAR(angle(mid.facing), 0.5 * (angle(k[i - 1].input.facing) + angle(k[i].input.facing)), 1e-9);
  }
  EXPECT_EQ(a.at(k[1].t + k[1].ramp), k[1].input);
  for (const char* bad : {"random:", "random:x1", "random:-3", "random:1234567890"})
    EXPECT_THROW(gen::JoystickSchedule::parse(bad), io::InputError) << bad;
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

// A style named by a command holds until another is named, and blends in over kStyleBlendTime after the change.
TEST(JoystickSchedule, StylesHoldAndBlendIn) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_joystick_styles";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "s.toml") << "[[command]]\nt = 0\npreset = \"forward\"\nstyle = \"normal\"\n"
                                << "[[command]]\nt = 4\npreset = \"left\"\n"
                                << "[[command]]\nt = 8\npreset = \"forward\"\nstyle = \"elderly\"\n";
  const auto s = stylewalk::generation::JoystickSchedule::fromFile(dir / "s.toml");
  EXPECT_EQ(s.at(5).style, "normal");  // kept
  EXPECT_TRUE(s.at(5).style_from.empty());
  const auto mid = s.at(8.5);
  EXPECT_EQ(mid.style, "elderly");
  EXPECT_EQ(mid.style_from, "normal");
  EXPECT_NEAR(mid.style_blend, 0.5, 1e-9);
  EXPECT_TRUE(s.at(9.5).style_from.empty());
  EXPECT_EQ(s.styles(), (std::vector<std::string>{"normal", "elderly"}));
  EXPECT_EQ(s.toJson(20)[2]["style"], "elderly");
}
