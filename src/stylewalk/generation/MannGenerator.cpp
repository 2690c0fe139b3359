#include "stylewalk/generation/MannGenerator.hpp"

#include <algorithm>

#include <chrono>
#include <cmath>
#include <limits>

#include "stylewalk/math/Constants.hpp"
#include "stylewalk/math/SO3.hpp"

namespace stylewalk::generation {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStandingTime = 0.3;  // s of network time with both feet down: the stop is over

// the network steps of the knot that ended in x
int networkStepsPerKnot(const GenerationState& x, const MannGeneratorParams& p) {
  return x.stopping ? p.stop_speedup : 1;
}
}

MannGeneratorParams MannGeneratorParams::fromConfig(io::Config& c) {
  MannGeneratorParams p;
  io::ConfigGroup g = c.group("generation");
  p.spatial_scaling = g.number("spatial_scaling", p.spatial_scaling, 0.05, 2);
  p.min_step_width = g.number("min_step_width", p.min_step_width, 0, 0.5);
  p.time_scaling = g.number("time_scaling", p.time_scaling, 0.25, 10);
  p.horizon = g.number("horizon", p.horizon, 0.1, 10);
  p.mpc_period = g.number("mpc_period", p.mpc_period, 0.005, 1);
  p.autoregression = AutoregressionParams::fromConfig(c);
  p.contacts.contact_height = g.number("contact_height", p.contacts.contact_height, 0, 0.2);
  p.contacts.release_height = g.number("release_height", p.contacts.release_height, 0, 0.2);
  p.contacts.switch_on_after = g.number("switch_on_after", p.contacts.switch_on_after, 0, 1);
  p.contacts.switch_off_after = g.number("switch_off_after", p.contacts.switch_off_after, 0, 1);
  p.contacts.release_speed = g.number("release_speed", p.contacts.release_speed, 0, 100);
  p.contacts.contact_speed = g.number("contact_speed", p.contacts.contact_speed, 0, 100);
  const std::string scaling = g.string("footstep_scaling", "relative");
  if (scaling == "per_foot") p.footstep_scaling = MannGeneratorParams::FootstepScaling::PerFoot;
  else if (scaling != "relative") throw io::InputError(g.full("footstep_scaling") + ": '" + scaling + "' is neither \"per_foot\" nor \"relative\"");
  p.min_step_length = g.number("min_step_length", p.min_step_length, 0, 1);
  p.min_step_yaw = g.number("min_step_yaw", p.min_step_yaw, 0, M_PI);
  p.min_swing_time = g.number("min_swing_time", p.min_swing_time, 0, 1);
  p.stop_speedup = g.integer("stop_speedup", p.stop_speedup, 1, 4);
  p.stop_speed = g.number("stop_speed", p.stop_speed, 0, 10);
  p.joystick = JoystickParams::fromConfig(c);
  p.command_reference = g.path("command_reference", p.command_reference);  // "": none
  p.style = g.string("style", p.style);
  p.validate();
  return p;
}

TrackingParams trackingParams(const MannGeneratorParams& p) {
  TrackingParams t;
  t.spatial_scaling = p.spatial_scaling;
  t.time_scaling = p.time_scaling;
  if (!p.command_reference.empty()) t.reference = readCommandReference(p.command_reference);
  return t;
}

int MannGeneratorParams::steps() const { return std::max(1, static_cast<int>(std::lround(horizon / knotPeriod()))); }

void MannGeneratorParams::validate() const {
  contacts.validate();
  const auto schedule = regenerationSchedule(mpc_period, kNetworkPeriod, time_scaling);
  if (schedule.merge_index > steps()) {
    throw io::InputError("generation.horizon (" + std::to_string(horizon) + " s) is shorter than the regeneration period " +
                         std::to_string(schedule.period) + " s = lcm(generation.mpc_period, time_scaling x 0.02 s)");
  }
}

MannTrajectoryGenerator::MannTrajectoryGenerator(MannWeights weights, const robot::MjModelPtr& model,
                                                 const MannGeneratorParams& p, const std::string& origin)
    : p_(p), net_(std::move(weights), model, p.autoregression, origin) {
  p_.validate();
  try {
    net_.setStyleWeights(net_.styleWeights(p.style));
  } catch (const io::InputError& e) {
    throw io::InputError("generation.style: " + std::string(e.what()) + " (" + origin + ")");
  }
}

GenerationState MannTrajectoryGenerator::initialState(const robot::JointVector& s, const Eigen::Isometry3d& base,
                                                      double t) {
  GenerationState x;
  x.net = net_.initialState(s, base);
  x.t = t;
  for (int f = 0; f < 2; ++f) {
    x.trigger[f] = ContactTrigger(p_.contacts, true);
    const Eigen::Isometry3d& sole = x.net.posture.sole[f];
    x.contact_nominal[f] = {sole.translation().x(), sole.translation().y(), 0.0};
    x.contact[f].position = x.contact_nominal[f];
    x.contact[f].yaw = math::yawOf(sole.linear());
    x.contact[f].t_on = -kInf;
    x.contact[f].t_off = kInf;
  }
  x.com = x.net.posture.com;
  x.base = x.net.posture.base_position;
  return x;
}

Eigen::Vector3d MannTrajectoryGenerator::scaledFootstep(const GenerationState& x, int foot, const Eigen::Vector3d& nominal,
                                                        double yaw) const {
  const double g = p_.spatial_scaling;
  const int other = 1 - foot;
  // the walking direction: the feet's mean yaw (each is toed out); the nominal and scaled yaws are the same
  const Eigen::Matrix3d R = math::rotZ(math::meanAngle(x.contact[other].yaw, yaw));
  Eigen::Vector3d landing;
  if (p_.footstep_scaling == MannGeneratorParams::FootstepScaling::PerFoot) {
    landing = x.contact[foot].position + g * (nominal - x.contact_nominal[foot]);  // eq. scaling, footsteps
  } else {
    Eigen::Vector3d local = R.transpose() * (nominal - x.contact_nominal[other]);
    local.x() *= g;
    landing = x.contact[other].position + R * local;
  }
  if (p_.min_step_width <= 0) return landing;
  Eigen::Vector3d local = R.transpose() * (landing - x.contact[other].position);
  const double side = foot == 0 ? 1.0 : -1.0;  // the left foot lands left of the right one
  local.y() = side * std::max(side * local.y(), p_.min_step_width);
  return x.contact[other].position + R * local;
}

void MannTrajectoryGenerator::advance(GenerationState& x, const DesiredTrajectory& d, bool stop,
                                      std::array<control::ContactSequence, 2>& feet) {
  // a stop sped up once the network has slowed down, until it stands (both feet down for kStandingTime) or walks
  const double speed = x.net.posture.com_velocity.head<2>().norm();
  const bool standing = x.inContact(0) && x.inContact(1) &&
                        x.t - std::max(x.contact[0].t_on, x.contact[1].t_on) >= kStandingTime * p_.time_scaling;
  x.stopping = stop && !standing && (x.stopping || speed < p_.stop_speed);
  const int n = networkStepsPerKnot(x, p_);
  for (int i = 0; i < n; ++i) networkStep(x, d, feet, p_.knotPeriod() / n);
}

void MannTrajectoryGenerator::networkStep(GenerationState& x, const DesiredTrajectory& d,
                                          std::array<control::ContactSequence, 2>& feet, double dt) {
  const MannPosture& P = x.net.posture;
  const Eigen::Vector3d com_before = P.com, base_before = P.base_position;
  const std::array<Eigen::Vector2d, 2> sole_before{P.sole[0].translation().head<2>(), P.sole[1].translation().head<2>()};
  net_.step(x.net, d);
  const double g = p_.spatial_scaling;
  x.t += dt;
  x.com += g * (P.com - com_before);  // eq. scaling, CoM: step to step
  x.base += g * (P.base_position - base_before);
  for (int f = 0; f < 2; ++f) {
    const bool was = x.trigger[f].inContact();
    // a foot leaves contact only while the other one supports the robot: no flight phases, which the network's
    // low swings would otherwise give (a foot lifting before the other has landed)
    const bool support = x.inContact(1 - f);
    const double speed = support ? (P.sole[f].translation().head<2>() - sole_before[f]).norm() / kNetworkPeriod : 0.0;
    const bool now = (was && !support) || x.trigger[f].update(P.lowest_corner[f], speed, kNetworkPeriod);
    if (was && !now) {
      x.contact[f].t_off = x.t;
      feet[f].steps.back().t_off = x.t;
    } else if (!was && now) {
      const Eigen::Vector3d nominal(P.sole[f].translation().x(), P.sole[f].translation().y(), 0.0);
      const double yaw = math::yawOf(P.sole[f].linear());
      const bool in_place = (nominal - x.contact_nominal[f]).norm() < p_.min_step_length &&
                            std::abs(math::wrapAngle(yaw - x.contact[f].yaw)) < p_.min_step_yaw;
      if (in_place || x.t - x.contact[f].t_off < p_.min_swing_time * dt / kNetworkPeriod - 1e-9) {  // no step
        x.contact[f].t_off = kInf;
        feet[f].steps.back().t_off = kInf;
        continue;
      }
      control::Footstep step;
      step.position = scaledFootstep(x, f, nominal, yaw);
      step.yaw = yaw;
      step.t_on = x.t;
      step.t_off = kInf;
      x.contact[f] = step;
      x.contact_nominal[f] = nominal;
      feet[f].steps.push_back(step);
    }
  }
}

namespace {

GeneratedKnot knotOf(const GenerationState& x, const MannGeneratorParams& p) {
  const MannPosture& P = x.net.posture;
  GeneratedKnot k;
  k.t = x.t;
  k.base_position = x.base;
  k.base_orientation = P.base_orientation;
  k.s = P.s;
  k.com = x.com;
  const double rate = networkStepsPerKnot(x, p);
  k.com_velocity = P.com_velocity * (p.spatial_scaling * rate / p.time_scaling);
  k.angular_momentum = P.angular_momentum * (rate / p.time_scaling);
  k.contact = {x.inContact(0), x.inContact(1)};
  k.joint_limit_excess = P.joint_limit_excess;
  return k;
}

}  // namespace

void MannTrajectoryGenerator::generate(const GenerationState& x0, const JoystickInput& joystick,
                                       GeneratedTrajectory& out) {
  const DesiredTrajectory d = desiredTrajectory(p_.joystick, joystick);
  if (!net_.styles().empty()) {  // the horizon's style inputs: the command's style, blended in after a change
    const auto weights = [&](const std::string& s) { return net_.styleWeights(s.empty() ? p_.style : s); };
    const Eigen::VectorXf to = weights(joystick.style);
    const float b = static_cast<float>(std::clamp(joystick.style_blend, 0.0, 1.0));
    net_.setStyleWeights(joystick.style_from == joystick.style || b >= 1 ? to : (1 - b) * weights(joystick.style_from) + b * to);
  }
  out.knots.clear();
  out.states.clear();
  for (int f = 0; f < 2; ++f) {
    out.feet[f].steps.clear();
    out.feet[f].steps.push_back(x0.contact[f]);
  }
  out.states.push_back(x0);
  const bool stop = joystick.to_stop || motionType(joystick) == "stop";
  out.knots.push_back(knotOf(x0, p_));
  for (int k = 0; k < p_.steps(); ++k) {
    out.states.push_back(out.states.back());
    advance(out.states.back(), d, stop, out.feet);
    out.knots.push_back(knotOf(out.states.back(), p_));
    for (int f = 0; f < 2; ++f) {  // a swing that was no step: its knots were on the ground after all
      for (size_t i = out.knots.size() - 1; i > 0 && !out.knots[i - 1].contact[f] && out.knots[i].contact[f] &&
                                             out.feet[f].activeAt(out.knots[i - 1].t + 1e-9) >= 0;
           --i)
        out.knots[i - 1].contact[f] = true;
    }
  }
}

control::Plan toPlan(const GeneratedTrajectory& traj, double mpc_period) {
  const auto& K = traj.knots;
  const double dt = K.size() > 1 ? K[1].t - K[0].t : mpc_period;
  std::vector<Eigen::VectorXd> knots;
  knots.reserve(K.size());
  for (const auto& k : K) {
    Eigen::VectorXd v(9 + robot::kJoints);
    v << k.com, k.com_velocity, k.angular_momentum, k.s;
    knots.push_back(v);
  }
  const auto samples = resampleLinear(knots, dt, mpc_period, K.back().t - K.front().t);
  control::Plan out;
  out.feet[0] = traj.feet[0];
  out.feet[1] = traj.feet[1];
  out.posture = K.front().s;
  out.centroidal.t0 = out.postures.t0 = K.front().t;
  out.centroidal.dt = out.postures.dt = mpc_period;
  for (const auto& v : samples) {
    control::CentroidalSample c;
    c.com = v.segment<3>(0);
    c.com_vel = v.segment<3>(3);
    c.ang_mom = v.segment<3>(6);
    out.centroidal.samples.push_back(c);
    out.postures.samples.push_back(v.tail<robot::kJoints>());
  }
  // not generated: the ZMP of the linear inverted pendulum, zmp = c - c_z / g * cddot (central differences)
  auto& S = out.centroidal.samples;
  for (size_t k = 0; k < S.size(); ++k) {
    const size_t a = k > 0 ? k - 1 : k, b = std::min(k + 1, S.size() - 1);
    const double span = std::max<double>(static_cast<double>(b - a), 1.0) * mpc_period;
    const Eigen::Vector2d acc = (S[b].com_vel - S[a].com_vel).head<2>() / span;
    S[k].zmp = S[k].com.head<2>() - S[k].com.z() / math::kGravity * acc;
  }
  return out;
}

MannPlanner::MannPlanner(MannTrajectoryGenerator& generator, GenerationState initial)
    : gen_(generator),
      schedule_(regenerationSchedule(generator.params().mpc_period, kNetworkPeriod, generator.params().time_scaling)),
      start_(std::move(initial)) {}

const GeneratedTrajectory& MannPlanner::next(const JoystickInput& joystick) {
  gen_.generate(start_, joystick, traj_);
  start_ = traj_.states[static_cast<size_t>(schedule_.merge_index)];
  return traj_;
}

AsyncMannGenerator::AsyncMannGenerator(MannWeights weights, const robot::MjModelPtr& model,
                                       const MannGeneratorParams& p)
    : gen_(std::move(weights), model, p), worker_([this] { gen_.generate(x0_, joystick_, out_); }) {}

void AsyncMannGenerator::request(const GenerationState& x0, const JoystickInput& joystick) {
  worker_.wait();
  x0_ = x0;
  joystick_ = joystick;
  worker_.submit();
}

const GeneratedTrajectory& AsyncMannGenerator::result() {
  worker_.wait();
  return out_;
}

}  // namespace stylewalk::generation
