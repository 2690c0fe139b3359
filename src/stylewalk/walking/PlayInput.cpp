#include "stylewalk/walking/PlayInput.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <toml++/toml.h>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::walking {

namespace {

const std::set<std::string> kKeys = {"w", "a", "s", "d", "q", "e", "up", "down", "left", "right", "space", "r",
                                     "1", "2", "3", "4", "5", "6", "7", "8"};

bool isDigit(const std::string& k) { return k.size() == 1 && k[0] >= '1' && k[0] <= '8'; }

}  // namespace

generation::JoystickInput PlayInput::joystick() const {
  if (gamepad_) return *gamepad_;
  const auto on = [&](const char* a, const char* b) { return held_.count(a) || held_.count(b); };
  generation::JoystickInput in;
  in.motion = {double(on("w", "up")) - double(on("s", "down")), double(on("a", "left")) - double(on("d", "right"))};
  if (in.motion.norm() > 1) in.motion.normalize();
  const double facing = double(held_.count("q") > 0) - double(held_.count("e") > 0);
  in.facing = facing == 0 ? Eigen::Vector2d::UnitX() : Eigen::Vector2d(0, facing);
  return in;
}

InputActions PlayInput::apply(const InputEvent& e, double heading_yaw) {
  InputActions a;
  if (e.key.empty()) {  // a drag
    const Eigen::Vector2d f = dragForce(e.drag_px, e.camera_azimuth_deg);
    if (f.norm() < 1e-9) return a;
    sim::Push p;
    p.force_n = std::min(f.norm(), kMaxDragForce);
    p.duration_s = std::clamp(e.held_s, 0.1, 1.0);
    p.dir_deg = (std::atan2(f.y(), f.x()) - heading_yaw) * 180 / std::numbers::pi;
    p.body = e.body;
    p.label = "drag";
    a.push = p;
    return a;
  }
  if (e.key == "gamepad") {
    const generation::JoystickInput before = joystick();
    generation::JoystickInput in;
    in.motion = e.motion, in.facing = e.facing.normalized();
    if (in == generation::JoystickInput{}) gamepad_.reset();
    else gamepad_ = in;
    if (!(joystick() == before)) a.joystick = joystick();
    return a;
  }
  if (!e.press) {
    if (held_.erase(e.key)) a.joystick = joystick();
    return a;
  }
  if (e.ctrl && isDigit(e.key)) {
    sim::Push p;
    p.force_n = kPresetPushForce, p.duration_s = kPresetPushDuration;
    p.dir_deg = 45.0 * (e.key[0] - '1');
    p.label = "preset " + e.key;
    a.push = p;
  } else if (isDigit(e.key)) {
    if (e.key[0] <= '7') a.style = e.key[0] - '0';
  } else if (e.key == "space") {
    held_.clear();
    a.joystick = joystick();
  } else if (e.key == "r") {
    a.reset = true;
  } else if (held_.insert(e.key).second) {
    a.joystick = joystick();
  }
  return a;
}

generation::JoystickInput gamepadJoystick(double left_x, double left_y, double right_x) {
  const auto dead = [](double v) { return std::abs(v) < 0.2 ? 0.0 : (v - std::copysign(0.2, v)) / 0.8; };
  generation::JoystickInput in;
  in.motion = {-dead(left_y), -dead(left_x)};
  if (in.motion.norm() > 1) in.motion.normalize();
  const double angle = -dead(right_x) * std::numbers::pi / 2;
  in.facing = {std::cos(angle), std::sin(angle)};
  return in;
}

Eigen::Vector2d dragForce(const Eigen::Vector2d& drag_px, double azimuth_deg) {
  const double az = azimuth_deg * std::numbers::pi / 180;
  const Eigen::Vector2d forward(std::cos(az), std::sin(az)), right(std::sin(az), -std::cos(az));
  return kDragNewtonPerPixel * (drag_px.x() * right + drag_px.y() * forward);
}

std::vector<InputEvent> readInputScript(const std::filesystem::path& file) {
  toml::table t;
  try {
    t = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw io::InputError("input script " + file.string() + ": " + std::string(e.description()));
  }
  const auto* events = t["event"].as_array();
  if (!events) throw io::InputError("input script " + file.string() + ": no [[event]] tables");
  std::vector<InputEvent> out;
  for (size_t i = 0; i < events->size(); ++i) {
    const auto fail = [&](const std::string& what) {
      throw io::InputError("input script " + file.string() + ": event[" + std::to_string(i) + "]: " + what);
    };
    const auto* e = (*events)[i].as_table();
    if (!e) fail("not a table");
    for (const auto& [k, v] : *e)
      if (!std::set<std::string>{"t", "key", "action", "ctrl", "drag", "body", "held", "azimuth", "motion", "facing"}
               .count(std::string(k.str())))
        fail("unknown key '" + std::string(k.str()) + "'");
    InputEvent ev;
    const auto time = (*e)["t"].value<double>();
    if (!time || !std::isfinite(*time) || *time < 0) fail("'t' must be a time >= 0 s");
    ev.t = *time;
    ev.ctrl = (*e)["ctrl"].value_or(false);
    if (const auto* drag = (*e)["drag"].as_array()) {
      if (drag->size() != 2 || !(*drag)[0].is_number() || !(*drag)[1].is_number()) fail("'drag' must be [dx, dy] in px");
      ev.key.clear();
      ev.drag_px = {(*drag)[0].value<double>().value(), (*drag)[1].value<double>().value()};
      ev.body = (*e)["body"].value_or(std::string("chest"));
      ev.held_s = (*e)["held"].value_or(0.2);
      ev.camera_azimuth_deg = (*e)["azimuth"].value_or(150.0);
      out.push_back(ev);
      continue;
    }
    if (const auto* motion = (*e)["motion"].as_array()) {
      const auto pair = [&](const toml::array* v, const char* name) {
        if (!v || v->size() != 2 || !(*v)[0].is_number() || !(*v)[1].is_number())
          fail(std::string("'") + name + "' must be [x, y]");
        return Eigen::Vector2d((*v)[0].value<double>().value(), (*v)[1].value<double>().value());
      };
      ev.key = "gamepad";
      ev.motion = pair(motion, "motion");
      if ((*e)["facing"]) ev.facing = pair((*e)["facing"].as_array(), "facing");
      if (ev.motion.norm() > 1 + 1e-9 || ev.facing.norm() < 1e-9) fail("'motion' must lie in the unit disc, 'facing' be non-zero");
      out.push_back(ev);
      continue;
    }
    ev.key = (*e)["key"].value_or(std::string());
    std::transform(ev.key.begin(), ev.key.end(), ev.key.begin(), [](unsigned char c) { return std::tolower(c); });
    if (!kKeys.count(ev.key)) fail("'key' must be one of w a s d q e up down left right space r 1-8 (or give 'drag')");
    const std::string action = (*e)["action"].value_or(std::string("tap"));
    if (action != "press" && action != "release" && action != "tap") fail("'action' must be press, release or tap");
    ev.press = action != "release";
    out.push_back(ev);
    if (action == "tap") {
      InputEvent up = ev;
      up.t += 0.1, up.press = false;
      out.push_back(up);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const InputEvent& a, const InputEvent& b) { return a.t < b.t; });
  return out;
}

}  // namespace stylewalk::walking
