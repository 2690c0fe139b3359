#include "stylewalk/generation/Joystick.hpp"

#include <cmath>

namespace stylewalk::generation {

JoystickParams JoystickParams::fromConfig(io::Config& c) {
  JoystickParams p;
  const std::string k = "generation.joystick.";
  p.base_vel_norm = c.number(k + "base_vel_norm", p.base_vel_norm, 0, 3);
  p.ellipsoid_forward_axis = c.number(k + "ellipsoid_forward_axis", p.ellipsoid_forward_axis, 0, 10);
  p.ellipsoid_side_axis = c.number(k + "ellipsoid_side_axis", p.ellipsoid_side_axis, 0, 10);
  p.ellipsoid_backward_axis = c.number(k + "ellipsoid_backward_axis", p.ellipsoid_backward_axis, 0, 10);
  p.ellipsoid_scaling_factor = c.number(k + "ellipsoid_scaling_factor", p.ellipsoid_scaling_factor, 0, 10);
  p.max_facing_angle_forward = c.number(k + "max_facing_angle_forward", p.max_facing_angle_forward, 0, M_PI);
  p.max_facing_angle_backward = c.number(k + "max_facing_angle_backward", p.max_facing_angle_backward, 0, M_PI);
  p.max_facing_angle_side_opposite =
      c.number(k + "max_facing_angle_side_opposite", p.max_facing_angle_side_opposite, 0, M_PI);
  p.max_facing_angle_side_same = c.number(k + "max_facing_angle_side_same", p.max_facing_angle_side_same, 0, M_PI);
  p.forward_direction_threshold = c.number(k + "forward_direction_threshold", p.forward_direction_threshold, -1, 1);
  p.side_direction_threshold = c.number(k + "side_direction_threshold", p.side_direction_threshold, 0, 1);
  return p;
}

bool isJoystickPreset(const std::string& name) {
  for (const char* preset : {"forward", "backward", "left", "right", "stop"})
    if (name == preset) return true;
  return false;
}

JoystickInput joystickPreset(const std::string& name) {
  JoystickInput in;
  if (name == "forward") in.motion = {1, 0};
  else if (name == "backward") in.motion = {-1, 0};
  else if (name == "left") in.motion = {1, 0}, in.facing = {0, 1};
  else if (name == "right") in.motion = {1, 0}, in.facing = {0, -1};
  else if (name != "stop") throw io::InputError("joystick: unknown preset '" + name + "' (forward, backward, left, right, stop)");
  return in;
}

namespace {

constexpr double kTiny = 1e-4;  // a direction with every component below this is "none"

double maxFacingAngle(const JoystickParams& p, const Eigen::Vector2d& motion, const Eigen::Vector2d& facing) {
  if (motion.x() < p.forward_direction_threshold) return p.max_facing_angle_backward;
  if (std::abs(motion.y()) > p.side_direction_threshold) {
    return motion.y() * facing.y() >= 0 ? p.max_facing_angle_side_same : p.max_facing_angle_side_opposite;
  }
  return p.max_facing_angle_forward;
}

// The facing direction the user may ask for: straight ahead without motion, else within the maximum angle.
Eigen::Vector2d clampedFacing(const JoystickParams& p, const Eigen::Vector2d& motion, const Eigen::Vector2d& raw) {
  if ((motion.array().abs() <= kTiny).all() || (raw.array().abs() <= kTiny).all()) return Eigen::Vector2d::UnitX();
  const double a = maxFacingAngle(p, motion, raw);
  const Eigen::Vector2d f = raw.normalized();
  if (f.x() >= std::cos(a)) return f;
  return {std::cos(a), std::copysign(std::sin(a), f.y())};
}

Eigen::Vector2d bezier(const Eigen::Vector2d& control, const Eigen::Vector2d& end, double t) {
  return 2 * (1 - t) * t * control + t * t * end;  // the start point is the origin
}

}  // namespace

DesiredTrajectory desiredTrajectory(const JoystickParams& p, const JoystickInput& in) {
  const Eigen::Vector2d m = (in.motion.array().abs() <= kTiny).all() ? Eigen::Vector2d::Zero() : in.motion.normalized();
  const double s = p.ellipsoid_scaling_factor;
  const Eigen::Vector2d control(m.x() >= 0 ? s * std::min(p.ellipsoid_forward_axis, m.x())
                                           : s * std::max(-p.ellipsoid_backward_axis, m.x()),
                                0.0);
  const Eigen::Vector2d end(m.x() * s * (m.x() >= 0 ? p.ellipsoid_forward_axis : p.ellipsoid_backward_axis),
                            m.y() * s * p.ellipsoid_side_axis);
  const Eigen::Vector2d facing = clampedFacing(p, m, in.facing);
  DesiredTrajectory d;
  constexpr double h = 1.0 / kFuturePoints;  // knots 0 (the base) .. 6; point i is knot i + 1
  for (int i = 0; i < kFuturePoints; ++i) {
    const double t = (i + 1) * h;
    d.position[i] = bezier(control, end, t);
    d.facing[i] = t * Eigen::Vector2d::UnitX() + (1 - t) * facing;
    // velocity: forward difference towards the next knot, at the constant norm; the last repeats
    const Eigen::Vector2d ahead = i + 1 < kFuturePoints ? bezier(control, end, t + h) - d.position[i]
                                                         : d.position[i] - bezier(control, end, t - h);
    d.velocity[i] = ahead.norm() > 0 ? Eigen::Vector2d(p.base_vel_norm * ahead.normalized()) : Eigen::Vector2d::Zero();
  }
  return d;
}

JoystickSchedule::JoystickSchedule(JoystickInput constant) : commands_{{0.0, constant}} {}

JoystickSchedule JoystickSchedule::fromFile(const std::filesystem::path& file) {
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw io::InputError("joystick schedule " + file.string() + ": " + std::string(e.description()));
  } catch (const std::exception& e) {
    throw io::InputError("joystick schedule " + file.string() + ": cannot read it");
  }
  const auto fail = [&](int i, const std::string& what) {
    throw io::InputError("joystick schedule " + file.string() + ": command " + std::to_string(i) + ": " + what);
  };
  const auto* list = t["command"].as_array();
  if (!list || list->empty()) {
    throw io::InputError("joystick schedule " + file.string() + ": needs [[command]] tables (t, preset or motion)");
  }
  JoystickSchedule s;
  s.commands_.clear();
  int i = 0;
  for (const auto& node : *list) {
    const auto* c = node.as_table();
    if (!c) fail(i, "not a table");
    const auto vec2 = [&](const char* key, Eigen::Vector2d def) {
      const auto* a = (*c)[key].as_array();
      if (!a) return def;
      if (a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number()) fail(i, std::string(key) + " must be [x, y]");
      return Eigen::Vector2d((*a)[0].value<double>().value(), (*a)[1].value<double>().value());
    };
    for (const auto& [key, v] : *c) {
      if (key != "t" && key != "preset" && key != "motion" && key != "facing") fail(i, "unknown key '" + std::string(key.str()) + "'");
    }
    const auto time = (*c)["t"].value<double>();
    if (!time || *time < 0 || (!s.commands_.empty() && *time <= s.commands_.back().first)) {
      fail(i, "t must be a number >= 0, increasing");
    }
    JoystickInput in;
    if (const auto preset = (*c)["preset"].value<std::string>()) {
      if ((*c).contains("motion") || (*c).contains("facing")) fail(i, "preset or motion/facing, not both");
      try {
        in = joystickPreset(*preset);
      } catch (const io::InputError& e) {
        fail(i, e.what());
      }
    } else {
      if (!(*c).contains("motion")) fail(i, "needs preset or motion");
      in.motion = vec2("motion", in.motion);
      in.facing = vec2("facing", in.facing);
    }
    s.commands_.push_back({*time, in});
    ++i;
  }
  if (s.commands_.front().first > 0) s.commands_.insert(s.commands_.begin(), {0.0, JoystickInput{}});
  return s;
}

JoystickSchedule JoystickSchedule::parse(const std::string& preset_or_file) {
  if (isJoystickPreset(preset_or_file)) return JoystickSchedule(joystickPreset(preset_or_file));
  if (!std::filesystem::exists(preset_or_file)) {
    throw io::InputError("--joystick: '" + preset_or_file + "' is neither a preset (forward, backward, left, right, stop) nor a file");
  }
  return fromFile(preset_or_file);
}

const JoystickInput& JoystickSchedule::at(double t) const {
  size_t i = 0;
  while (i + 1 < commands_.size() && commands_[i + 1].first <= t) ++i;
  return commands_[i].second;
}

}  // namespace stylewalk::generation
