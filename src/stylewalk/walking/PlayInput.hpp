#pragma once
// The live input of `stylewalk play`: keys, mouse drags and scripted events go through the same code. Keys held
// make the joystick (W/S or up/down: motion forward/backward, A/D or left/right: sideways, Q/E: facing left or
// right, both with the motion: a turn, alone: turning on the spot; space: stop, every key let go), Ctrl+1..8 the
// preset pushes (68 N x 0.2 s on the chest, every 45 deg counter-clockwise from forward), 1-7 a style, R a reset.
// A Ctrl+drag on a body pushes it along the drag: 68 N per 100 px, at most 150 N, for as long as it was held
// (0.1-1 s), from the moment it is let go. A gamepad's sticks (key "gamepad") give the joystick directly while
// either is off centre; the keys take over again when both are back.
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stylewalk/generation/Joystick.hpp"
#include "stylewalk/sim/Push.hpp"

namespace stylewalk::walking {

struct InputEvent {
  double t = 0;       // s of simulated time: when a scripted event is due (live events: now)
  std::string key;    // w a s d q e up down left right space r 1-8, "gamepad" (the sticks below), empty: a drag
  bool press = true;  // false: the key is let go
  bool ctrl = false;  // Ctrl held
  // a drag: the mouse's move on the screen (px, right and up), the camera's azimuth (deg) and the body grabbed
  Eigen::Vector2d drag_px = Eigen::Vector2d::Zero();
  double camera_azimuth_deg = 150, held_s = 0.2;
  std::string body = "chest";
  // a gamepad: the left stick's motion (forward, left; unit disc) and the facing the right stick asks (unit)
  Eigen::Vector2d motion = Eigen::Vector2d::Zero(), facing = Eigen::Vector2d::UnitX();
};

// What an event asks of the run.
struct InputActions {
  std::optional<generation::JoystickInput> joystick;  // a new command
  std::optional<sim::Push> push;                      // t_s left 0: the caller sets it to now
  std::optional<int> style;                           // 1-7
  bool reset = false;
};

inline constexpr double kPresetPushForce = 68.0, kPresetPushDuration = 0.2;  // N, s (the paper's largest push)
inline constexpr double kDragNewtonPerPixel = 0.68, kMaxDragForce = 150.0;   // N/px, N

class PlayInput {
 public:
  // `heading_yaw`: the robot's heading (rad, world) when the event comes, for a drag's direction.
  InputActions apply(const InputEvent& e, double heading_yaw);
  generation::JoystickInput joystick() const;  // from the keys held

 private:
  std::set<std::string> held_;
  std::optional<generation::JoystickInput> gamepad_;  // while a stick is off centre
};

// A gamepad's state as the joystick: left stick (x right, y down, -1..1) the motion, right stick's x the facing
// (full deflection: 90 deg aside), a dead zone of 0.2 on each.
generation::JoystickInput gamepadJoystick(double left_x, double left_y, double right_x);

// A drag on the screen as a horizontal force in the world (N): right and up on the screen seen from a camera at
// `azimuth_deg` (MuJoCo's: it looks along (cos, sin) of it).
Eigen::Vector2d dragForce(const Eigen::Vector2d& drag_px, double azimuth_deg);

// A scripted input file (`play --input FILE.toml`): [[event]] tables with t (s, required) and either key (with
// action "press", "release" or "tap" = press then release 0.1 s later; default "tap", ctrl = true|false) or
// drag = [dx, dy] (px; body, default "chest"; held, default 0.2 s; azimuth, default 150 deg), or a gamepad's
// sticks: motion = [forward, left] and facing = [x, y] (default [1, 0]). Sorted by t.
// Throws io::InputError naming the event and key that is wrong.
std::vector<InputEvent> readInputScript(const std::filesystem::path& file);

}  // namespace stylewalk::walking
