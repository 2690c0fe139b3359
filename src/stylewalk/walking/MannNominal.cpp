#include "stylewalk/walking/MannNominal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stylewalk/generation/Joystick.hpp"
#include "stylewalk/generation/Mann.hpp"

namespace stylewalk::walking {

namespace {
constexpr size_t kStepCapacity = 1024;  // per foot: the plans grow without allocating in the control loop
}  // namespace

std::filesystem::path defaultMannModelPath() {
  return std::filesystem::path(STYLEWALK_ROOT) / "models" / "mann" / "default.mann";
}

MannPlannerParams MannPlannerParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("planner.mann");
  MannPlannerParams p;
  if (!g.string("model", "").empty()) p.model = g.path("model", {});  // empty: shipped
  p.joystick = g.string("joystick", p.joystick);
  if (!generation::JoystickSchedule::isSpec(p.joystick)) p.joystick = g.path("joystick", {}).string();  // a schedule file, relative to the config
  p.start_time = g.number("start_time", p.start_time, 0.5, 60);
  p.duration = g.number("duration", p.duration, 0.1, 3600);
  p.com_height = g.number("com_height", p.com_height, 0.5, 0.8);
  p.standing_centre_time = g.number("standing_centre_time", p.standing_centre_time, 0, 10);
  p.generator = generation::MannGeneratorParams::fromConfig(c);
  return p;
}

MannNominal::MannNominal(const MannPlannerParams& p, const robot::MjModelPtr& model, const robot::JointVector& posture,
                         const Eigen::Isometry3d& base, control::Plan& plan)
    : p_(p),
      joystick_(generation::JoystickSchedule::parse(p.joystick)),
      generator_(generation::readMann(p.model), model, p.generator),
      schedule_(generation::regenerationSchedule(p.generator.mpc_period, generation::kNetworkPeriod,
                                                 p.generator.time_scaling)),
      next_t_(p.start_time),
      timing_(schedule_.period * 1e3),
      tracking_(joystick_, p.start_time, generation::trackingParams(p.generator)),
      truth_kinematics_(model) {
  truth_soles_[0] = truth_kinematics_.frame("l_sole");
  truth_soles_[1] = truth_kinematics_.frame("r_sole");
  for (const auto& s : joystick_.styles()) {  // before the thread generates with one
    try {
      generator_.generator().checkStyle(s);
    } catch (const io::InputError& e) {
      throw io::InputError("joystick schedule " + p.joystick + ": " + e.what());
    }
  }
  const generation::GenerationState x0 = generator_.generator().initialState(posture, base, p.start_time);
  const robot::JointVector standing = posture;  // `posture` may be plan.posture
  plan = {};
  for (int f = 0; f < 2; ++f) {
    plan.feet[f].steps.reserve(kStepCapacity);
    plan.feet[f].steps.push_back(x0.contact[f]);  // on the ground from -inf
  }
  planStanding(x0.com, plan);
  plan.posture = standing;
  knots_.emplace_back();
  knots_.back().t = p.start_time;
  knots_.back().base_position = x0.base;
  generator_.request(x0, joystick_.at(0.0));
}

bool MannNominal::update(double t, control::Plan& plan) {
  if (!due(t)) return false;
  const generation::GeneratedTrajectory& traj = generator_.result();
  timing_.add(generator_.lastMs());
  const control::Plan resampled = generation::toPlan(traj, p_.generator.mpc_period);
  knots_ = traj.knots;
  merge(resampled, plan);
  // the next one starts at the merge index, with the joystick as the user holds it now; `traj` is the worker's
  // again once requested
  const auto& restart = traj.states.at(static_cast<size_t>(schedule_.merge_index));
  next_t_ = restart.t;
  generator_.request(restart, joystick_.at(t - p_.start_time));
  ++regenerations_;
  return true;
}

void MannNominal::planStanding(const Eigen::Vector3d& com0, control::Plan& plan) const {
  // the CoM lowers to com_height along half a cosine in the first 80 % of the standing time
  const double dt = p_.generator.mpc_period, t_settle = 0.8 * p_.start_time, shift = p_.com_height - com0.z();
  plan.centroidal.t0 = 0;
  plan.centroidal.dt = dt;
  plan.centroidal.samples.clear();
  for (int k = 0; k * dt <= p_.start_time + 1e-9; ++k) {
    const double a = std::min(k * dt / t_settle, 1.0);
    control::CentroidalSample s;
    s.com = com0 + Eigen::Vector3d(0, 0, shift * 0.5 * (1 - std::cos(M_PI * a)));
    s.com_vel.z() = a < 1 ? shift * 0.5 * M_PI / t_settle * std::sin(M_PI * a) : 0.0;
    s.zmp = com0.head<2>();
    plan.centroidal.samples.push_back(s);
  }
}

void MannNominal::merge(const control::Plan& traj, control::Plan& plan) const {
  for (int f = 0; f < 2; ++f) {
    auto& steps = plan.feet[f].steps;
    const auto& fresh = traj.feet[f].steps;
    // fresh[0] is the contact the trajectory starts from: the plan's step with the same touchdown
    size_t j = steps.size();
    while (j > 0 && steps[j - 1].t_on != fresh.front().t_on) --j;
    if (j == 0) throw std::logic_error("MannNominal: a generated trajectory does not continue the plan");
    steps.resize(j - 1);
    steps.insert(steps.end(), fresh.begin(), fresh.end());
  }
  plan.centroidal = traj.centroidal;
  for (auto& sample : plan.centroidal.samples) {  // the authors' constant CoM height (the network's bobs)
    sample.com.z() = p_.com_height;
    sample.com_vel.z() = 0;
  }
  if (p_.standing_centre_time > 0) centreStandingCom(plan);
  plan.posture = traj.posture;
  plan.postures = traj.postures;
}

void MannNominal::centreStandingCom(control::Plan& plan) const {
  auto& c = plan.centroidal;
  for (size_t k = 0; k < c.samples.size(); ++k) {
    const double t = c.t0 + c.dt * static_cast<double>(k);
    const int l = plan.feet[0].activeAt(t), r = plan.feet[1].activeAt(t);
    if (l < 0 || r < 0) continue;
    const control::Footstep &left = plan.feet[0].steps[static_cast<size_t>(l)],
                            &right = plan.feet[1].steps[static_cast<size_t>(r)];
    if (std::isfinite(left.t_off) || std::isfinite(right.t_off)) continue;  // a step follows: still walking
    const double a = std::clamp((t - std::max(left.t_on, right.t_on)) / p_.standing_centre_time, 0.0, 1.0);
    const Eigen::Vector2d mid = 0.5 * (left.position.head<2>() + right.position.head<2>());
    control::CentroidalSample& s = c.samples[k];
    s.com.head<2>() += a * (mid - s.com.head<2>());
    s.com_vel.head<2>() *= 1 - a;
    s.zmp += a * (mid - s.zmp);
  }
}

int MannNominal::steps(const control::Plan& control, double t) const {
  int n = 0;
  for (const auto& seq : control.feet)
    for (const auto& step : seq.steps) n += step.t_on > 0 && step.t_on <= t;
  return n;
}

void MannNominal::observe(const robot::TrueState& truth) {
  constexpr double kFootDown = 20.0;  // N: a foot carrying at least this is on the ground
  // the heading is the feet's mean yaw: the pelvis turns by up to 45 deg within a step, the feet do not
  truth_kinematics_.setState(truth.base_pos, truth.base_quat, truth.s);
  const double heading = math::meanAngle(math::yawOf(truth_kinematics_.framePose(truth_soles_[0]).linear()),
                                         math::yawOf(truth_kinematics_.framePose(truth_soles_[1]).linear()));
  tracking_.add(truth.t, truth.base_pos.head<2>(), heading,
                truth.l_contacts > 0 && truth.l_contact_force.z() > kFootDown,
                truth.r_contacts > 0 && truth.r_contact_force.z() > kFootDown);
}

void MannNominal::addSummary(nlohmann::json& s, double t_end) const {
  s["mann"] = {{"model", std::filesystem::absolute(p_.model).string()}, {"joystick", p_.joystick},
               {"style", p_.generator.style}, {"start_time_s", p_.start_time}, {"time_scaling", p_.generator.time_scaling},
               {"spatial_scaling", p_.generator.spatial_scaling},
               {"regeneration_period_s", period()}, {"regenerations", regenerations_}};
  s["joystick_schedule"] = joystick_.toJson(t_end - p_.start_time);
  s["tracking"] = tracking_.summary();
}

Eigen::Vector3d MannNominal::baseAt(double t) const {
  size_t i = 0;
  while (i + 1 < knots_.size() && knots_[i + 1].t <= t) ++i;
  return knots_[i].base_position;
}

}  // namespace stylewalk::walking
