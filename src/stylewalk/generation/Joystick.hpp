#pragma once
// The user's joystick turned into the desired future base trajectory the autoregression blends in
// (the authors' MANNAutoregressiveInputBuilder, reference-implementation.md sect. 1 "mann.ini" and sect. 2):
// a quadratic Bezier from the base to an end point on an ellipse scaled by the motion direction, velocities
// of constant norm along it, and a facing direction clamped to a maximum angle and interpolated linearly
// back to straight ahead. Everything is in the current facing-direction frame (x forward, y left).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "stylewalk/generation/MannFeatures.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::generation {

struct JoystickParams {
  double base_vel_norm = 0.4;                 // m/s, norm of the desired base velocities
  double ellipsoid_forward_axis = 3.0;        // end point of the Bezier: motion x * scaling * axis (x >= 0)
  double ellipsoid_side_axis = 0.3;           //   motion y * scaling * side axis
  double ellipsoid_backward_axis = 0.8;       //   motion x * scaling * backward axis (x < 0)
  double ellipsoid_scaling_factor = 0.4;      // also scales the control point (scaling * min(axis, x))
  double max_facing_angle_forward = 0.20;     // rad
  double max_facing_angle_backward = 0.10;    // rad, motion x below forward_direction_threshold
  double max_facing_angle_side_opposite = 0.26;  // rad, sideways motion, facing to the other side
  double max_facing_angle_side_same = 0.17;   // rad, sideways motion, facing to the same side
  double forward_direction_threshold = 0.2;   // motion x (unit motion direction)
  double side_direction_threshold = 0.2;      // |motion y|
  static JoystickParams fromConfig(io::Config& c);  // keys generation.joystick.*
};

// Motion and facing directions in the facing frame; only their directions count (0: stop / straight ahead).
struct JoystickInput {
  Eigen::Vector2d motion = Eigen::Vector2d::Zero();
  Eigen::Vector2d facing = Eigen::Vector2d::UnitX();
  bool operator==(const JoystickInput&) const = default;
};

// The named inputs of `generate --joystick`: forward, backward, left (walk forward turning left), right, stop.
JoystickInput joystickPreset(const std::string& name);  // throws io::InputError for another name
bool isJoystickPreset(const std::string& name);          // one of those names

// The 6 future points of the network's window (0.2 s apart), desired by the user.
struct DesiredTrajectory {
  std::array<Eigen::Vector2d, kFuturePoints> position, facing, velocity;
};
DesiredTrajectory desiredTrajectory(const JoystickParams& p, const JoystickInput& in);

// Joystick inputs over time: each holds from its start time (robot time, s) to the next one's.
class JoystickSchedule {
 public:
  explicit JoystickSchedule(JoystickInput constant = {});
  // A TOML file of [[command]] tables: t = S, then preset = "NAME" or motion = [x, y] (and facing = [x, y]).
  static JoystickSchedule fromFile(const std::filesystem::path& file);
  // "forward" etc. or a path to a schedule file.
  static JoystickSchedule parse(const std::string& preset_or_file);
  const JoystickInput& at(double t) const;

 private:
  std::vector<std::pair<double, JoystickInput>> commands_;
};

}  // namespace stylewalk::generation
