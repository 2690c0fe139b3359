// The live input of `stylewalk play` (walking/PlayInput): keys held -> joystick, presets and drags -> pushes,
// the scripted input file; and the live joystick command of the schedule it drives.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/walking/PlayInput.hpp"

namespace sw = stylewalk;
using sw::walking::InputEvent;

namespace {

InputEvent key(const std::string& k, bool press = true, bool ctrl = false) {
  InputEvent e;
  e.key = k, e.press = press, e.ctrl = ctrl;
  return e;
}

}  // namespace

TEST(PlayInput, KeysHeldMakeTheJoystick) {
  sw::walking::PlayInput in;
  auto a = in.apply(key("w"), 0);
  ASSERT_TRUE(a.joystick);
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "forward");
  a = in.apply(key("q"), 0);
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "turn_left");
  a = in.apply(key("w", false), 0);  // facing held alone: turning on the spot
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "spot_left");
  EXPECT_FALSE(in.apply(key("w", false), 0).joystick);  // not held: nothing changes
  in.apply(key("down"), 0);
  a = in.apply(key("space"), 0);  // stop: every key let go
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "stop");
  EXPECT_EQ(sw::generation::motionType(in.joystick()), "stop");
}

TEST(PlayInput, PresetPushesAndStyles) {
  sw::walking::PlayInput in;
  auto a = in.apply(key("3", true, true), 0);
  ASSERT_TRUE(a.push);
  EXPECT_DOUBLE_EQ(a.push->force_n, 68.0);
  EXPECT_DOUBLE_EQ(a.push->duration_s, 0.2);
  EXPECT_DOUBLE_EQ(a.push->dir_deg, 90.0);  // Ctrl+3: left
  EXPECT_FALSE(a.joystick);
  a = in.apply(key("3"), 0);
  ASSERT_TRUE(a.style);
  EXPECT_EQ(*a.style, 3);
  EXPECT_FALSE(in.apply(key("8"), 0).style);  // 8 without Ctrl: no style
}

// A drag to the right on the screen of a camera looking along +x pushes towards -y (the robot's right when it
// faces +x); its force grows with the drag and is capped.
TEST(PlayInput, DragsPushAlongTheDragOnTheGround) {
  const Eigen::Vector2d f = sw::walking::dragForce({100, 0}, 0.0);
  EXPECT_NEAR(f.x(), 0, 1e-9);
  EXPECT_NEAR(f.y(), -68, 1e-9);
  EXPECT_NEAR(sw::walking::dragForce({0, 100}, 90.0).y(), 68, 1e-9);  // up on the screen: away from the camera
  sw::walking::PlayInput in;
  InputEvent e;
  e.key.clear(), e.drag_px = {100, 0}, e.camera_azimuth_deg = 0, e.held_s = 0.3;
  const auto a = in.apply(e, M_PI / 2);  // the robot faces +y: -y is behind it
  ASSERT_TRUE(a.push);
  EXPECT_NEAR(a.push->force_n, 68, 1e-9);
  EXPECT_NEAR(std::remainder(a.push->dir_deg - 180, 360), 0, 1e-9);
  EXPECT_DOUBLE_EQ(a.push->duration_s, 0.3);
  e.drag_px = {1000, 0};
  EXPECT_DOUBLE_EQ(in.apply(e, 0).push->force_n, sw::walking::kMaxDragForce);
}

TEST(PlayInput, ScriptsAreSortedAndBadOnesNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_play_input";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ok.toml") << "[[event]]\nt = 3\ndrag = [0, 50]\n[[event]]\nt = 1\nkey = \"W\"\n";
  const auto events = sw::walking::readInputScript(dir / "ok.toml");
  ASSERT_EQ(events.size(), 3u);  // the tap: press and release
  EXPECT_EQ(events[0].key, "w");
  EXPECT_TRUE(events[0].press);
  EXPECT_FALSE(events[1].press);
  EXPECT_NEAR(events[1].t, 1.1, 1e-12);
  EXPECT_TRUE(events[2].key.empty());
  std::ofstream(dir / "bad.toml") << "[[event]]\nt = 1\nkey = \"k\"\n";
  try {
    sw::walking::readInputScript(dir / "bad.toml");
    FAIL() << "no error";
  } catch (const sw::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("event[0]"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "typo.toml") << "[[event]]\nt = 1\nkey = \"w\"\nactoin = \"press\"\n";
  EXPECT_THROW(sw::walking::readInputScript(dir / "typo.toml"), sw::io::InputError);
}

TEST(JoystickSchedule, LiveCommandsReplaceTheFuture) {
  sw::generation::JoystickSchedule s;
  s.set(2.0, sw::generation::joystickPreset("forward"), 0.5);
  EXPECT_EQ(s.commands().size(), 2u);
  EXPECT_EQ(sw::generation::motionType(s.at(1.9)), "stop");
  EXPECT_NEAR(s.at(2.25).motion.x(), 0.5, 1e-12);  // half way through the ramp
  s.set(2.0, sw::generation::joystickPreset("forward"), 0.5);  // the same command again: nothing new
  EXPECT_EQ(s.commands().size(), 2u);
  s.set(1.0, sw::generation::joystickPreset("left"), 0.0);  // earlier than the last: from the last one's time
  ASSERT_EQ(s.commands().size(), 2u);
  EXPECT_EQ(sw::generation::motionType(s.at(3.0)), "turn_left");
}

// A gamepad's sticks drive the joystick while off centre; the keys held take over when they are back.
TEST(PlayInput, GamepadSticksOverrideTheKeysWhileOffCentre) {
  const auto still = sw::walking::gamepadJoystick(0.1, -0.15, 0.19);  // inside the dead zone
  EXPECT_EQ(sw::generation::motionType(still), "stop");
  const auto turn = sw::walking::gamepadJoystick(0, -1, -1);  // stick forward, right stick to the left
  EXPECT_NEAR(turn.motion.x(), 1, 1e-12);
  EXPECT_NEAR(turn.facing.y(), 1, 1e-12);
  EXPECT_EQ(sw::generation::motionType(turn), "turn_left");
  sw::walking::PlayInput in;
  in.apply(key("s"), 0);
  InputEvent pad;
  pad.key = "gamepad", pad.motion = turn.motion, pad.facing = turn.facing;
  auto a = in.apply(pad, 0);
  ASSERT_TRUE(a.joystick);
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "turn_left");
  pad.motion = still.motion, pad.facing = still.facing;
  a = in.apply(pad, 0);
  ASSERT_TRUE(a.joystick);
  EXPECT_EQ(sw::generation::motionType(*a.joystick), "backward");  // S still held
  const auto dir = std::filesystem::temp_directory_path() / "stylewalk_play_input";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "pad.toml") << "[[event]]\nt = 2\nmotion = [0.5, 0]\nfacing = [0, 1]\n";
  const auto events = sw::walking::readInputScript(dir / "pad.toml");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].key, "gamepad");
  EXPECT_DOUBLE_EQ(events[0].motion.x(), 0.5);
  std::ofstream(dir / "pad_bad.toml") << "[[event]]\nt = 2\nmotion = [2, 0]\n";
  EXPECT_THROW(sw::walking::readInputScript(dir / "pad_bad.toml"), sw::io::InputError);
}
