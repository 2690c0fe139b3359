#pragma once
// The user's joystick turned into the desired future base trajectory the autoregression blends in, in the
// current facing-direction frame (x forward, y left). Two builders:
//  "data" (default): the window the network saw in training for that command, a base moving at the
//     training set's speed for the motion type and turning at its yaw rate (a unicycle arc: the facing grows
//     steadily along the window, as in the walk + turn clips); the speeds are in network (mocap) units;
//  "authors": the authors' MANNAutoregressiveInputBuilder (reference-implementation.md sect. 1 "mann.ini" and
//     sect. 2): a quadratic Bezier from the base to an end point on an ellipse scaled by the motion
//     direction, velocities of constant norm along it, and a facing direction clamped to a maximum angle and
//     interpolated linearly back to straight ahead.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "stylewalk/generation/MannFeatures.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::generation {

enum class JoystickBuilder { Data, Authors };

struct JoystickParams {
  JoystickBuilder builder = JoystickBuilder::Data;  // generation.joystick.builder: "data" | "authors"
  // data: network time, robot scale; the training set's medians (models/mann/command_reference.json, which
  // `stylewalk dataset` writes) unless noted
  double forward_speed = 0.66;   // m/s, walking forward (and turning, unless turn_speed)
  // m/s, walking forward with the facing held 90 deg aside, a share of it in between (0: forward_speed)
  double turn_speed = 0;
  double backward_speed = 0.34;  // m/s, walking backward
  double lateral_speed = 0.30;   // m/s, sideways component of the motion (no clip of the set walks sideways)
  // rad/s, walking with the facing held 90 deg aside. The walk + turn clips' median is 0.46; asked for that the
  // shipped network turns its base but stops stepping (8 steps in 20 s); at 0.36 it walks at 0.91-0.94 of the
  // reference speed and turns at 0.89-0.99 of the reference yaw rate
  double turn_yaw_rate = 0.36;
  double spot_yaw_rate = 0.55;   // rad/s, turning on the spot (no motion, facing aside; no such clip)
  // m/s, forward while turning on the spot. The network has no clip that turns on the spot: asked for no motion
  // it turns its base without stepping, and the feet then snap round at the next walk. With the forward speed it
  // turns in a tight walking circle (0.3-0.4 m across in 20 s), stepping (0: none)
  double spot_speed = 0.66;
  // authors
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

// Motion and facing directions in the facing frame (0: stop / straight ahead). The authors' builder takes
// their directions only; the data builder takes the motion's length (clamped to 1) as the stick's deflection
// and the facing's angle from ahead (clamped to 90 deg) as the share of the turning yaw rate.
struct JoystickInput {
  Eigen::Vector2d motion = Eigen::Vector2d::Zero();
  Eigen::Vector2d facing = Eigen::Vector2d::UnitX();
  // The style walked ("": the generation's own, generation.style); for kStyleBlendTime after a change the
  // network's style inputs blend from `style_from` ((1 - style_blend) of it) to `style`.
  std::string style, style_from;
  double style_blend = 1.0;
  bool to_stop = false;  // ramping towards a stop (the motion still shrinking to none)
  bool operator==(const JoystickInput&) const = default;
};
inline constexpr double kStyleBlendTime = 1.0;  // s of robot time over which a style change blends in

// The named inputs of `generate --joystick`: forward, backward, left (walk forward turning left), right, stop,
// spot-left and spot-right (turn on the spot).
JoystickInput joystickPreset(const std::string& name);  // throws io::InputError for another name
bool isJoystickPreset(const std::string& name);          // one of those names
// The motion type of an input: stop, forward, backward, turn_left, turn_right, spot_left, spot_right, lateral.
std::string motionType(const JoystickInput& in);

// The 6 future points of the network's window (0.2 s apart), desired by the user.
struct DesiredTrajectory {
  std::array<Eigen::Vector2d, kFuturePoints> position, facing, velocity;
};
DesiredTrajectory desiredTrajectory(const JoystickParams& p, const JoystickInput& in);

// One command of a schedule: from t on, reached from the previous command over `ramp` seconds (motion
// linearly, the facing by its angle).
struct JoystickCommand {
  double t = 0, ramp = 0;  // s
  JoystickInput input;
};

// Joystick inputs over time: each holds from its start time (robot time, s) to the next one's.
class JoystickSchedule {
 public:
  explicit JoystickSchedule(JoystickInput constant = {});
  // A TOML file of [[command]] tables: t = S, then preset = "NAME" or motion = [x, y] (and facing = [x, y]),
  // and optionally ramp = S and style = "NAME" (kept by the commands after it until one names another).
  static JoystickSchedule fromFile(const std::filesystem::path& file);
  // Seeded random commands: segments of 2-10 s (forward, backward, turn left/right while walking, turn on the
  // spot, stop), each reached over a 0.5-1 s ramp, up to `until` seconds.
  static JoystickSchedule random(unsigned seed, double until = 7200);
  // "forward" etc., "random:SEED" or a path to a schedule file.
  static JoystickSchedule parse(const std::string& spec);
  static bool isSpec(const std::string& spec);  // a preset or random:SEED (not a file)
  JoystickInput at(double t) const;
  // A live command (`stylewalk play`): from t on (no earlier than the last command), reached over `ramp` s from
  // the previous command; the commands after t are dropped. An empty style keeps the previous command's.
  void set(double t, JoystickInput in, double ramp);
  // Every style a command names.
  std::vector<std::string> styles() const;
  const std::vector<JoystickCommand>& commands() const { return commands_; }
  // The commands that start before `until` (t, ramp, type, motion, facing), for summary.json.
  nlohmann::json toJson(double until) const;

 private:
  std::vector<JoystickCommand> commands_;
};

}  // namespace stylewalk::generation
