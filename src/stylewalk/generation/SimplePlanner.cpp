#include "stylewalk/generation/SimplePlanner.hpp"

#include <cmath>
#include <limits>

#include "stylewalk/math/Constants.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace stylewalk::generation {

using control::Footstep;
using control::kLeft;
using control::kRight;

SimplePlannerParams SimplePlannerParams::fromConfig(io::Config& c) {
  SimplePlannerParams p;
  io::ConfigGroup g = c.group("planner.simple");
  p.forward_steps = g.integer("forward_steps", p.forward_steps, 0, 1000);
  p.step_length = g.number("step_length", p.step_length, 0, 0.4);
  p.turn_angle = g.number("turn_angle_deg", p.turn_angle * 180 / M_PI, -360, 360) * M_PI / 180;
  p.turn_per_step = g.number("turn_per_step_deg", p.turn_per_step * 180 / M_PI, 1, 45) * M_PI / 180;
  p.turn_step_length = g.number("turn_step_length", p.turn_step_length, 0, 0.3);
  p.lateral_steps = g.integer("lateral_steps", p.lateral_steps, 0, 100);
  p.lateral_step = g.number("lateral_step", p.lateral_step, -0.2, 0.2);
  p.swing_time = g.number("swing_time", p.swing_time, 0.2, 3);
  p.double_support_time = g.number("double_support_time", p.double_support_time, 0.02, 3);
  p.initial_wait = g.number("initial_wait", p.initial_wait, 0.5, 10);
  p.final_wait = g.number("final_wait", p.final_wait, 0.5, 10);
  p.com_height = g.number("com_height", p.com_height, 0.5, 0.8);
  p.sample_time = g.number("sample_time", p.sample_time, 0.002, 0.1);
  return p;
}

namespace {

struct Frame2 {  // the walking frame: mid-point between the feet, heading
  double x, y, yaw;
  Frame2 moved(double dx, double dy, double dyaw) const {
    return {x + std::cos(yaw) * dx - std::sin(yaw) * dy, y + std::sin(yaw) * dx + std::cos(yaw) * dy, yaw + dyaw};
  }
};

struct Swing {
  int foot;
  double dx, dy, dyaw;  // walking-frame increment, in the walking frame
};

std::vector<Swing> script(const SimplePlannerParams& p) {
  std::vector<Swing> s;
  int foot = kRight;
  auto add = [&](double dx, double dy, double dyaw) {
    s.push_back({foot, dx, dy, dyaw});
    foot = 1 - foot;
  };
  for (int i = 0; i < p.forward_steps; ++i) add(p.step_length, 0, 0);
  const int turns = static_cast<int>(std::ceil(std::abs(p.turn_angle) / p.turn_per_step - 1e-9));
  for (int i = 0; i < turns; ++i) add(p.turn_step_length, 0, p.turn_angle / turns);
  add(0, 0, 0);  // square the feet
  const int lead = p.lateral_step >= 0 ? kLeft : kRight;  // the foot on the side of the motion opens each step
  if (p.lateral_steps > 0 && foot != lead) add(0, 0, 0);
  for (int i = 0; i < p.lateral_steps; ++i) {
    add(0, p.lateral_step, 0);
    add(0, 0, 0);
  }
  return s;
}

}  // namespace

SimplePlan planSimpleWalk(const SimplePlannerParams& p, const Eigen::Isometry3d soles[2], const Eigen::Vector3d& com0,
                          const Eigen::Vector3d& base0, const robot::JointVector& posture) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  SimplePlan out;
  control::Plan& plan = out.plan;
  plan.posture = posture;
  const double yaw[2] = {math::yawOf(soles[0].linear()), math::yawOf(soles[1].linear())};
  const Eigen::Vector3d mid = 0.5 * (soles[0].translation() + soles[1].translation());
  const double half_width = 0.5 * (soles[0].translation() - soles[1].translation()).head<2>().norm();
  Frame2 F{mid.x(), mid.y(), yaw[0] + 0.5 * math::wrapAngle(yaw[1] - yaw[0])};
  const Frame2 F0 = F;
  for (int k = 0; k < 2; ++k) {
    Footstep f;
    f.position = soles[k].translation();
    f.position.z() = 0;
    f.yaw = yaw[k];
    f.t_on = -kInf;
    plan.feet[k].steps.push_back(f);
  }

  // ZMP knots (time, position): linear in between, constant outside.
  std::vector<std::pair<double, Eigen::Vector2d>> zmp = {{0.0, com0.head<2>()}};
  const double period = p.swing_time + p.double_support_time;
  double t_lift = p.initial_wait;
  const auto swings = script(p);
  for (const Swing& s : swings) {
    const int stance = 1 - s.foot;
    const Eigen::Vector2d stance_xy = plan.feet[stance].steps.back().position.head<2>();
    zmp.push_back({t_lift - p.double_support_time, zmp.back().second});
    zmp.push_back({t_lift, stance_xy});
    zmp.push_back({t_lift + p.swing_time, stance_xy});
    F = F.moved(s.dx, s.dy, s.dyaw);
    const double side = s.foot == kLeft ? half_width : -half_width;
    const Frame2 landing = F.moved(0, side, 0);
    Footstep& lifted = plan.feet[s.foot].steps.back();
    lifted.t_off = t_lift;
    Footstep f;
    f.position = Eigen::Vector3d(landing.x, landing.y, 0);
    f.yaw = landing.yaw;
    f.t_on = t_lift + p.swing_time;
    f.t_off = kInf;
    plan.feet[s.foot].steps.push_back(f);
    t_lift += period;
  }
  const double t_last_land = t_lift - p.double_support_time;
  const Eigen::Vector2d final_mid =
      0.5 * (plan.feet[0].steps.back().position + plan.feet[1].steps.back().position).head<2>();
  zmp.push_back({t_last_land, zmp.back().second});
  zmp.push_back({t_last_land + p.double_support_time, final_mid});
  out.end_time = t_last_land + p.final_wait;
  out.swings = static_cast<int>(swings.size());
  // the base keeps its initial offset from the walking frame
  const Eigen::Vector2d off = math::rotZ(-F0.yaw).topLeftCorner<2, 2>() * (base0.head<2>() - Eigen::Vector2d(F0.x, F0.y));
  out.final_base_xy = Eigen::Vector2d(F.x, F.y) + math::rotZ(F.yaw).topLeftCorner<2, 2>() * off;

  // DCM backward, CoM forward, on a fine grid; then sampled every sample_time.
  const double h = 0.002, g = math::kGravity, omega = std::sqrt(g / p.com_height), decay = std::exp(-omega * h);
  const int n = static_cast<int>(std::ceil(out.end_time / h)) + 1;
  std::vector<Eigen::Vector2d> z(n), xi(n);
  size_t seg = 0;
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    while (seg + 1 < zmp.size() && zmp[seg + 1].first <= t) ++seg;
    if (seg + 1 >= zmp.size()) {
      z[i] = zmp.back().second;
    } else {
      const double t0 = zmp[seg].first, t1 = zmp[seg + 1].first;
      const double a = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
      z[i] = (1 - a) * zmp[seg].second + a * zmp[seg + 1].second;
    }
  }
  xi[n - 1] = z[n - 1];
  for (int i = n - 2; i >= 0; --i) xi[i] = z[i] + (xi[i + 1] - z[i]) * decay;
  plan.centroidal.t0 = 0;
  plan.centroidal.dt = p.sample_time;
  const int every = std::max(1, static_cast<int>(std::lround(p.sample_time / h)));
  Eigen::Vector2d c = com0.head<2>();
  const double t_settle = 0.8 * p.initial_wait;  // CoM height moves to com_height during the first wait
  for (int i = 0; i < n; ++i) {
    const double t = i * h;
    if (i % every == 0) {
      control::CentroidalSample s;
      const double a = std::min(1.0, t / t_settle);
      s.com << c, com0.z() + (p.com_height - com0.z()) * 0.5 * (1 - std::cos(M_PI * a));
      s.com_vel << omega * (xi[i] - c),
          t < t_settle ? (p.com_height - com0.z()) * 0.5 * M_PI / t_settle * std::sin(M_PI * a) : 0.0;
      s.zmp = z[i];
      plan.centroidal.samples.push_back(s);
    }
    c = xi[i] + (c - xi[i]) * decay;
  }
  return out;
}

SimplePlan planFromStandingPosture(const SimplePlannerParams& p, const robot::MjModelPtr& model) {
  robot::RobotModel kin(model);
  const robot::JointVector s0 = robot::initialPosture();
  const Eigen::Isometry3d base0 = robot::standingBasePose(kin, s0);
  kin.setState(base0.translation(), Eigen::Quaterniond(base0.linear()), s0);
  const Eigen::Isometry3d soles[2] = {kin.framePose(kin.frame("l_sole")), kin.framePose(kin.frame("r_sole"))};
  SimplePlan plan = planSimpleWalk(p, soles, kin.comPosition(), base0.translation(), s0);
  plan.start_base = base0;
  return plan;
}

}  // namespace stylewalk::generation
