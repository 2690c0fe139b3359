#include "stylewalk/mocap/CommandReference.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "stylewalk/mocap/Features.hpp"

namespace stylewalk::mocap {

namespace {

constexpr int kAheadPoint = kPastPoints - 1 + 5;  // the window's point 1 s ahead of the present
constexpr double kAheadS = 1.0;

bool has(const std::string& s, const char* token) { return s.find(token) != std::string::npos; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

struct Samples {
  std::vector<double> speed, vx, vy, yaw_rate;
  int clips = 0;
};

}  // namespace

std::string clipMotionType(const std::string& name, bool mirrored) {
  const auto turn = [&](bool left) { return (left != mirrored) ? "turn_left" : "turn_right"; };
  if (has(name, kReversedSuffix)) return has(name, "_walk_") || has(name, "_FW") ? "backward" : "";
  if (has(name, "walk-turn-left")) return turn(true);
  if (has(name, "walk-turn-right")) return turn(false);
  if (has(name, "walk-back") || has(name, "_BW")) return "backward";
  if (has(name, "_walk_") || has(name, "_FW")) return "forward";
  if (has(name, "_ID")) return "idle";
  return "";
}

nlohmann::json commandReference(const io::Dataset& d, double gamma, double eta) {
  std::map<std::string, Samples> by_type;
  for (const auto& c : d.clips) {
    const std::string type = clipMotionType(c.name, c.mirrored);
    if (type.empty() || c.name.find(kReversedSuffix) != std::string::npos) continue;  // a human's walk, not a replay
    Samples& s = by_type[type];
    ++s.clips;
    for (int r = c.first; r < c.first + c.count; ++r) {
      const auto x = d.X.row(r);
      const Eigen::Vector2d p(x[2 * kAheadPoint], x[2 * kAheadPoint + 1]);
      if ((type == "forward" && p.x() <= 0) || (type == "backward" && p.x() >= 0)) continue;  // the other way
      const Eigen::Vector2d f(x[2 * kPoints + 2 * kAheadPoint], x[2 * kPoints + 2 * kAheadPoint + 1]);
      s.speed.push_back(p.norm() / kAheadS);
      s.vx.push_back(p.x() / kAheadS);
      s.vy.push_back(p.y() / kAheadS);
      s.yaw_rate.push_back(std::atan2(f.y(), f.x()) / kAheadS);
    }
  }
  nlohmann::json types = nlohmann::json::object();
  for (const auto& [type, s] : by_type) {
    const double speed = median(s.speed), vx = median(s.vx), vy = median(s.vy), w = median(s.yaw_rate);
    types[type] = {{"clips", s.clips},
                   {"samples", s.speed.size()},
                   {"speed_mps", speed},
                   {"forward_velocity_mps", vx},
                   {"lateral_velocity_mps", vy},
                   {"yaw_rate_rad_s", w},
                   {"scaled",
                    {{"speed_mps", speed * gamma / eta},
                     {"forward_velocity_mps", vx * gamma / eta},
                     {"lateral_velocity_mps", vy * gamma / eta},
                     {"yaw_rate_rad_s", w / eta}}}};
  }
  return {{"what", "per motion type of the training clips: medians of the mean base velocity (facing frame) and "
                   "yaw rate over the next second, network time; 'scaled': after gamma and eta"},
          {"spatial_scaling", gamma},
          {"time_scaling", eta},
          {"motion_types", types}};
}

}  // namespace stylewalk::mocap
