#include "stylewalk/generation/Joystick.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace stylewalk::generation {

JoystickParams JoystickParams::fromConfig(io::Config& c) {
  JoystickParams p;
  io::ConfigGroup g = c.group("generation.joystick");
  const std::string builder = g.string("builder", "data");
  if (builder == "authors") p.builder = JoystickBuilder::Authors;
  else if (builder != "data") throw io::InputError(g.full("builder") + ": '" + builder + "' is neither \"data\" nor \"authors\"");
  p.forward_speed = g.number("forward_speed", p.forward_speed, 0, 3);
  p.turn_speed = g.number("turn_speed", p.turn_speed, 0, 3);
  p.backward_speed = g.number("backward_speed", p.backward_speed, 0, 3);
  p.lateral_speed = g.number("lateral_speed", p.lateral_speed, 0, 3);
  p.turn_yaw_rate = g.number("turn_yaw_rate", p.turn_yaw_rate, 0, 3);
  p.spot_yaw_rate = g.number("spot_yaw_rate", p.spot_yaw_rate, 0, 3);
  p.spot_speed = g.number("spot_speed", p.spot_speed, 0, 2);
  p.base_vel_norm = g.number("base_vel_norm", p.base_vel_norm, 0, 3);
  p.ellipsoid_forward_axis = g.number("ellipsoid_forward_axis", p.ellipsoid_forward_axis, 0, 10);
  p.ellipsoid_side_axis = g.number("ellipsoid_side_axis", p.ellipsoid_side_axis, 0, 10);
  p.ellipsoid_backward_axis = g.number("ellipsoid_backward_axis", p.ellipsoid_backward_axis, 0, 10);
  p.ellipsoid_scaling_factor = g.number("ellipsoid_scaling_factor", p.ellipsoid_scaling_factor, 0, 10);
  p.max_facing_angle_forward = g.number("max_facing_angle_forward", p.max_facing_angle_forward, 0, M_PI);
  p.max_facing_angle_backward = g.number("max_facing_angle_backward", p.max_facing_angle_backward, 0, M_PI);
  p.max_facing_angle_side_opposite =
      g.number("max_facing_angle_side_opposite", p.max_facing_angle_side_opposite, 0, M_PI);
  p.max_facing_angle_side_same = g.number("max_facing_angle_side_same", p.max_facing_angle_side_same, 0, M_PI);
  p.forward_direction_threshold = g.number("forward_direction_threshold", p.forward_direction_threshold, -1, 1);
  p.side_direction_threshold = g.number("side_direction_threshold", p.side_direction_threshold, 0, 1);
  return p;
}

namespace {

constexpr double kTiny = 1e-4;  // a direction with every component below this is "none"
constexpr double kTurning = 0.1;  // rad: a facing further than this from ahead asks for a turn
const char* const kPresets = "forward, backward, left, right, stop, spot-left, spot-right, random:SEED";

bool none(const Eigen::Vector2d& v) { return (v.array().abs() <= kTiny).all(); }
double facingAngle(const Eigen::Vector2d& f) { return none(f) ? 0.0 : std::atan2(f.y(), f.x()); }

}  // namespace

bool isJoystickPreset(const std::string& name) {
  for (const char* preset : {"forward", "backward", "left", "right", "stop", "spot-left", "spot-right"})
    if (name == preset) return true;
  return false;
}

JoystickInput joystickPreset(const std::string& name) {
  JoystickInput in;
  if (name == "forward") in.motion = {1, 0};
  else if (name == "backward") in.motion = {-1, 0};
  else if (name == "left") in.motion = {1, 0}, in.facing = {0, 1};
  else if (name == "right") in.motion = {1, 0}, in.facing = {0, -1};
  else if (name == "spot-left") in.facing = {0, 1};
  else if (name == "spot-right") in.facing = {0, -1};
  else if (name != "stop") throw io::InputError("joystick: unknown preset '" + name + "' (" + kPresets + ")");
  return in;
}

std::string motionType(const JoystickInput& in) {
  const double a = facingAngle(in.facing);
  const char* side = a > 0 ? "left" : "right";
  if (none(in.motion)) return std::abs(a) > kTurning ? std::string("spot_") + side : "stop";
  if (std::abs(in.motion.y()) > std::abs(in.motion.x())) return "lateral";
  if (in.motion.x() < 0) return "backward";
  return std::abs(a) > kTurning ? std::string("turn_") + side : "forward";
}

namespace {

double maxFacingAngle(const JoystickParams& p, const Eigen::Vector2d& motion, const Eigen::Vector2d& facing) {
  if (motion.x() < p.forward_direction_threshold) return p.max_facing_angle_backward;
  if (std::abs(motion.y()) > p.side_direction_threshold) {
    return motion.y() * facing.y() >= 0 ? p.max_facing_angle_side_same : p.max_facing_angle_side_opposite;
  }
  return p.max_facing_angle_forward;
}

// The facing direction the user may ask for: straight ahead without motion, else within the maximum angle.
Eigen::Vector2d clampedFacing(const JoystickParams& p, const Eigen::Vector2d& motion, const Eigen::Vector2d& raw) {
  if (none(motion) || none(raw)) return Eigen::Vector2d::UnitX();
  const double a = maxFacingAngle(p, motion, raw);
  const Eigen::Vector2d f = raw.normalized();
  if (f.x() >= std::cos(a)) return f;
  return {std::cos(a), std::copysign(std::sin(a), f.y())};
}

Eigen::Vector2d bezier(const Eigen::Vector2d& control, const Eigen::Vector2d& end, double t) {
  return 2 * (1 - t) * t * control + t * t * end;  // the start point is the origin
}

// Where a base moving at v (in the frame of its start) while turning at w is after t: the integral of R(w s) v.
Eigen::Vector2d arc(const Eigen::Vector2d& v, double w, double t) {
  if (std::abs(w * t) < 1e-9) return v * t;
  const double s = std::sin(w * t) / w, c = (1 - std::cos(w * t)) / w;
  return {s * v.x() - c * v.y(), c * v.x() + s * v.y()};
}

Eigen::Vector2d rotated(const Eigen::Vector2d& v, double a) {
  return {std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y()};
}

DesiredTrajectory dataTrajectory(const JoystickParams& p, const JoystickInput& in) {
  const double deflection = std::min(in.motion.norm(), 1.0);
  const double share = std::clamp(facingAngle(in.facing) / (M_PI / 2), -1.0, 1.0);
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  // m/s in the facing frame of now
  if (!none(in.motion)) {
    const Eigen::Vector2d u = in.motion.normalized() * deflection;
    const double turn = p.turn_speed > 0 ? p.turn_speed : p.forward_speed;
    const double forward = p.forward_speed + std::abs(share) * (turn - p.forward_speed);
    v = {u.x() * (u.x() >= 0 ? forward : p.backward_speed), u.y() * p.lateral_speed};
  }
  if (none(in.motion)) v.x() = std::abs(share) * p.spot_speed;
  const double w = share * (none(in.motion) ? p.spot_yaw_rate : p.turn_yaw_rate);
  DesiredTrajectory d;
  for (int i = 0; i < kFuturePoints; ++i) {
    const double t = (i + 1) * kPointStep * kNetworkPeriod;  // 0.2 s apart
    d.position[i] = arc(v, w, t);
    d.facing[i] = {std::cos(w * t), std::sin(w * t)};
    d.velocity[i] = rotated(v, w * t);
  }
  return d;
}

DesiredTrajectory authorsTrajectory(const JoystickParams& p, const JoystickInput& in) {
  const Eigen::Vector2d m = none(in.motion) ? Eigen::Vector2d::Zero() : in.motion.normalized();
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

}  // namespace

DesiredTrajectory desiredTrajectory(const JoystickParams& p, const JoystickInput& in) {
  return p.builder == JoystickBuilder::Data ? dataTrajectory(p, in) : authorsTrajectory(p, in);
}

JoystickSchedule::JoystickSchedule(JoystickInput constant) : commands_{{0.0, 0.0, constant}} {}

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
      const Eigen::Vector2d v((*a)[0].value<double>().value(), (*a)[1].value<double>().value());
      if (!v.allFinite()) fail(i, std::string(key) + " must be finite");
      return v;
    };
    for (const auto& [key, v] : *c) {
      if (key != "t" && key != "preset" && key != "motion" && key != "facing" && key != "ramp" && key != "style")
        fail(i, "unknown key '" + std::string(key.str()) + "'");
    }
    const auto time = (*c)["t"].value<double>();
    if (!time || !std::isfinite(*time) || *time < 0 || (!s.commands_.empty() && *time <= s.commands_.back().t)) {
      fail(i, "t must be a finite number >= 0, increasing");
    }
    const double ramp = (*c)["ramp"].value<double>().value_or(0.0);
    if (!(ramp >= 0 && ramp <= 10) || ((*c).contains("ramp") && !(*c)["ramp"].is_number())) fail(i, "ramp must be 0..10 s");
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
    in.style = (*c)["style"].value_or(s.commands_.empty() ? std::string() : s.commands_.back().input.style);
    if ((*c).contains("style") && (!(*c)["style"].is_string() || in.style.empty())) fail(i, "style must be a style's name");
    s.commands_.push_back({*time, ramp, in});
    ++i;
  }
  if (s.commands_.front().t > 0) s.commands_.insert(s.commands_.begin(), {0.0, 0.0, JoystickInput{}});
  return s;
}

JoystickSchedule JoystickSchedule::random(unsigned seed, double until) {
  // the types and their weights: walking most of the time, every kind of command often
  const std::pair<const char*, double> kinds[] = {{"forward", 3},   {"backward", 1},  {"left", 1.5}, {"right", 1.5},
                                                  {"spot-left", 1}, {"spot-right", 1}, {"stop", 1.5}};
  std::vector<double> weights;
  for (const auto& k : kinds) weights.push_back(k.second);
  std::mt19937 rng(seed);
  std::discrete_distribution<int> kind(weights.begin(), weights.end());
  std::uniform_real_distribution<double> length(2.0, 10.0), ramp(0.5, 1.0);
  JoystickSchedule s;
  s.commands_.clear();
  int last = -1;
  for (double t = 0; t < until;) {
    int k;
    do k = kind(rng);
    while (k == last);  // each segment changes the command
    s.commands_.push_back({t, t > 0 ? ramp(rng) : 0.0, joystickPreset(kinds[k].first)});
    last = k;
    t += length(rng);
  }
  return s;
}

bool JoystickSchedule::isSpec(const std::string& spec) { return isJoystickPreset(spec) || spec.rfind("random:", 0) == 0; }

JoystickSchedule JoystickSchedule::parse(const std::string& spec) {
  if (isJoystickPreset(spec)) return JoystickSchedule(joystickPreset(spec));
  if (spec.rfind("random:", 0) == 0) {
    const std::string seed = spec.substr(7);
    if (seed.empty() || seed.size() > 9 || seed.find_first_not_of("0123456789") != std::string::npos) {
      throw io::InputError("--joystick: '" + spec + "': random:SEED takes a seed of 1 to 9 digits");
    }
    return random(static_cast<unsigned>(std::stoul(seed)));
  }
  if (!std::filesystem::exists(spec)) {
    throw io::InputError("--joystick: '" + spec + "' is neither a preset (" + kPresets + ") nor a file");
  }
  return fromFile(spec);
}

std::vector<std::string> JoystickSchedule::styles() const {
  std::vector<std::string> out;
  for (const auto& c : commands_)
    if (!c.input.style.empty() && std::find(out.begin(), out.end(), c.input.style) == out.end()) out.push_back(c.input.style);
  return out;
}

void JoystickSchedule::set(double t, JoystickInput in, double ramp) {
  if (in.style.empty()) in.style = commands_.back().input.style;
  while (commands_.size() > 1 && commands_.back().t > t) commands_.pop_back();
  t = std::max(t, commands_.back().t);
  if (commands_.back().input == in) return;
  if (commands_.back().t == t && commands_.size() > 1) commands_.pop_back();  // replaced within the same tick
  commands_.push_back({t, ramp, in});
}

JoystickInput JoystickSchedule::at(double t) const {
  size_t i = 0;
  while (i + 1 < commands_.size() && commands_[i + 1].t <= t) ++i;
  const JoystickCommand& c = commands_[i];
  JoystickInput in = c.input;
  if (i == 0) return in;
  const JoystickInput& from = commands_[i - 1].input;
  if (t < c.t + c.ramp) {
    const double a = (t - c.t) / c.ramp;
    const double fa = facingAngle(from.facing), fb = facingAngle(c.input.facing);
    const double angle = fa + a * (fb - fa);
    in.motion = (1 - a) * from.motion + a * c.input.motion;
    in.facing = {std::cos(angle), std::sin(angle)};
    in.to_stop = motionType(c.input) == "stop";
  }
  if (from.style != c.input.style && t < c.t + kStyleBlendTime)
    in.style_from = from.style, in.style_blend = (t - c.t) / kStyleBlendTime;
  return in;
}

nlohmann::json JoystickSchedule::toJson(double until) const {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& c : commands_) {
    if (c.t >= until && !a.empty()) break;
    a.push_back({{"t_s", c.t},
                 {"ramp_s", c.ramp},
                 {"type", motionType(c.input)},
                 {"motion", {c.input.motion.x(), c.input.motion.y()}},
                 {"facing", {c.input.facing.x(), c.input.facing.y()}}});
    if (!c.input.style.empty()) a.back()["style"] = c.input.style;
  }
  return a;
}

}  // namespace stylewalk::generation
