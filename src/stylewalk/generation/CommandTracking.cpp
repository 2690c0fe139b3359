#include "stylewalk/generation/CommandTracking.hpp"

#include <cmath>
#include <fstream>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/math/SO3.hpp"

namespace stylewalk::generation {

std::filesystem::path defaultCommandReferencePath() {
  return std::filesystem::path(STYLEWALK_ROOT) / "models" / "mann" / "command_reference.json";
}

nlohmann::json readCommandReference(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw io::InputError("command reference " + file.string() + ": cannot read it");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw io::InputError("command reference " + file.string() + ": not JSON (" + e.what() + ")");
  }
  if (!j.contains("motion_types") || !j["motion_types"].is_object()) {
    throw io::InputError("command reference " + file.string() + ": no \"motion_types\" (written by stylewalk dataset)");
  }
  return j;
}

CommandTracker::CommandTracker(const JoystickSchedule& schedule, double t0, TrackingParams p)
    : schedule_(schedule), t0_(t0), p_(std::move(p)) {}

void CommandTracker::startSegment(size_t index, double t) {
  Segment s;
  s.t_start = t0_ + schedule_.commands()[index].t;
  s.t_end = t;
  s.command = schedule_.commands()[index].input;
  segments_.push_back(s);
  command_ = index;
}

void CommandTracker::add(double t, const Eigen::Vector2d& xy, double yaw, bool left_down, bool right_down) {
  const auto& commands = schedule_.commands();
  if (t < t0_) return;
  if (segments_.empty()) startSegment(0, t);
  while (command_ + 1 < commands.size() && t0_ + commands[command_ + 1].t <= t) startSegment(command_ + 1, t);
  Segment& s = segments_.back();
  const bool down[2] = {left_down, right_down};
  if (has_last_) {
    const double dt = t - last_t_;
    const double dyaw = math::wrapAngle(yaw - last_yaw_);
    if (t - s.t_start > p_.settle_s && dt > 0) {
      const double c = std::cos(last_yaw_ + 0.5 * dyaw), sn = std::sin(last_yaw_ + 0.5 * dyaw);
      const Eigen::Vector2d d = xy - last_xy_;
      s.distance_x += c * d.x() + sn * d.y();
      s.distance_y += -sn * d.x() + c * d.y();
      s.yaw_change += dyaw;
      s.measured_s += dt;
    }
    for (int f = 0; f < 2; ++f) {
      if (last_down_[f] && !down[f]) off_since_[f] = t;
      if (!down[f] && !lifted_[f] && t - off_since_[f] >= p_.min_lift_s - 1e-9) {
        lifted_[f] = true;
        if (s.first_lift_off < 0) s.first_lift_off = off_since_[f];
      }
      if (down[f] && lifted_[f]) s.last_touchdown = t, ++s.touchdowns, lifted_[f] = false;
    }
  }
  s.t_end = t;
  s.ends_down = !lifted_[0] && !lifted_[1];
  has_last_ = true;
  last_t_ = t, last_yaw_ = yaw, last_xy_ = xy;
  last_down_[0] = left_down, last_down_[1] = right_down;
}

nlohmann::json CommandTracker::segmentJson(const Segment& s) const {
  using Json = nlohmann::json;
  const std::string type = motionType(s.command);
  const bool measured = s.measured_s > 0;
  const double vx = measured ? s.distance_x / s.measured_s : 0, vy = measured ? s.distance_y / s.measured_s : 0;
  const double w = measured ? s.yaw_change / s.measured_s : 0;
  Json j = {{"t_s", s.t_start - t0_},
            {"duration_s", s.t_end - s.t_start},
            {"type", type},
            {"motion", {s.command.motion.x(), s.command.motion.y()}},
            {"facing", {s.command.facing.x(), s.command.facing.y()}},
            {"measured_s", s.measured_s},
            {"forward_velocity_mps", measured ? Json(vx) : Json()},
            {"lateral_velocity_mps", measured ? Json(vy) : Json()},
            {"yaw_rate_deg_s", measured ? Json(w * 180 / M_PI) : Json()},
            {"steps", s.touchdowns},
            {"start_latency_s", s.first_lift_off >= 0 && type != "stop" ? Json(s.first_lift_off - s.t_start) : Json()},
            {"stop_latency_s", Json()}};
  if (type == "stop" && s.ends_down) j["stop_latency_s"] = std::max(s.last_touchdown, s.t_start) - s.t_start;
  // the reference: walking types from the data; turning on the spot has none (no such clip), stop is at rest
  const Json* ref = nullptr;
  const std::string data_type = type.rfind("spot_", 0) == 0 || type == "stop" ? "" : type;
  if (p_.reference.is_object() && p_.reference["motion_types"].contains(data_type)) {
    ref = &p_.reference["motion_types"][data_type];
  }
  if (ref && measured) {
    const double deflection = std::min(s.command.motion.norm(), 1.0);
    const double ref_vx = ref->at("forward_velocity_mps").get<double>() * deflection * p_.spatial_scaling / p_.time_scaling;
    const double ref_w = ref->at("yaw_rate_rad_s").get<double>() / p_.time_scaling;
    j["reference"] = {{"forward_velocity_mps", ref_vx}, {"yaw_rate_deg_s", ref_w * 180 / M_PI}};
    constexpr double kMinVelocity = 0.01, kMinYawRate = 0.5 * M_PI / 180;  // below: a type without that motion
    j["velocity_ratio"] = std::abs(ref_vx) > kMinVelocity ? Json(vx / ref_vx) : Json();
    j["yaw_rate_ratio"] = std::abs(ref_w) > kMinYawRate ? Json(w / ref_w) : Json();
  }
  return j;
}

nlohmann::json CommandTracker::summary() const {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& s : segments_) a.push_back(segmentJson(s));
  return {{"settle_s", p_.settle_s}, {"min_lift_s", p_.min_lift_s}, {"segments", a}};
}

}  // namespace stylewalk::generation
