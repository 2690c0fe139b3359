#include "stylewalk/walking/Walking.hpp"

#include <chrono>
#include <cmath>
#include <initializer_list>
#include <string_view>
#include <utility>

#include "stylewalk/walking/LogColumns.hpp"

namespace stylewalk::walking {

namespace {
// The value of `s` among the named choices; throws io::InputError listing them.
template <class E>
E choose(const std::string& s, std::initializer_list<std::pair<std::string_view, E>> choices) {
  std::string names;
  for (const auto& [name, value] : choices) {
    if (s == name) return value;
    names += (names.empty() ? "" : " or ") + std::string(name);
  }
  throw io::InputError("must be " + names + ", got '" + s + "'");
}

// A config key read by `parse`; its error names the file and the key.
template <class Parse>
auto parseKey(io::ConfigGroup g, const std::string& key, const std::string& def, Parse parse) {
  try {
    return parse(g.string(key, def));
  } catch (const io::InputError& e) {
    throw io::InputError("config " + g.origin() + ": key '" + g.full(key) + "': " + e.what());
  }
}

JointVelocitySource parseJointVelocitySource(const std::string& s) {
  return choose<JointVelocitySource>(s, {{"finite_differences", JointVelocitySource::FiniteDifferences},
                                         {"kalman", JointVelocitySource::Kalman}});
}

const std::initializer_list<std::pair<std::string_view, AdjustMode>> kAdjustModes = {
    {"none", AdjustMode::None}, {"mpc", AdjustMode::Mpc}, {"rhp", AdjustMode::Rhp}, {"timing", AdjustMode::Timing}};
}  // namespace

AdjustMode parseAdjustMode(const std::string& s) { return choose<AdjustMode>(s, kAdjustModes); }

const char* adjustModeName(AdjustMode m) {
  for (const auto& [name, mode] : kAdjustModes)
    if (mode == m) return name.data();
  return "?";
}

std::vector<std::string> adjustModeNames() {
  std::vector<std::string> names;
  for (const auto& choice : kAdjustModes) names.emplace_back(choice.first);
  return names;
}

PlannerKind parsePlannerKind(const std::string& s) {
  return choose<PlannerKind>(s, {{"simple", PlannerKind::Simple}, {"mann", PlannerKind::Mann}});
}

WalkingParams WalkingParams::fromConfig(io::Config& c) {
  // the walking stack's own keys live in the groups of the layers they tune
  io::ConfigGroup control = c.group("control"), estimation = c.group("estimation"), adjustment = c.group("adjustment");
  WalkingParams p;
  p.planner_kind = parseKey(c.group("planner"), "source", "simple", parsePlannerKind);
  p.planner = generation::SimplePlannerParams::fromConfig(c);
  p.mann = MannPlannerParams::fromConfig(c);
  p.control = control::TrajectoryControlParams::fromConfig(c);
  p.mpc = adjustment::CentroidalMpcParams::fromConfig(c);
  p.adjust = parseKey(adjustment, "mode", "none", parseAdjustMode);
  p.step_timing = adjustment::StepTimingParams::fromConfig(c);
  p.contact_gate = control::ContactGateParams::fromConfig(c);
  p.min_foot_force = control.number("min_foot_force", p.min_foot_force, 0, 500);
  p.velocity_window = estimation.number("velocity_window", p.velocity_window, 0.002, 0.12);
  p.velocity_filter_time = estimation.number("velocity_filter_time", p.velocity_filter_time, 0, 1);
  p.feedback_gain[0] = adjustment.number("feedback_gain_position", p.feedback_gain[0], 0, 1);
  p.feedback_gain[1] = adjustment.number("feedback_gain_velocity", p.feedback_gain[1], 0, 1);
  p.feedback_gain[2] = adjustment.number("feedback_gain_angular_momentum", p.feedback_gain[2], 0, 1);
  p.feedback_filter_time[0] = adjustment.number("feedback_filter_time_position", p.feedback_filter_time[0], 0, 10);
  p.feedback_filter_time[1] = adjustment.number("feedback_filter_time_velocity", p.feedback_filter_time[1], 0, 10);
  p.feedback_filter_time[2] =
      adjustment.number("feedback_filter_time_angular_momentum", p.feedback_filter_time[2], 0, 10);
  p.external_wrench = estimation::ExternalWrenchParams::fromConfig(c);
  p.disturbance = adjustment::DisturbanceParams::fromConfig(estimation);
  p.joint_velocity = parseKey(estimation, "joint_velocity", "finite_differences", parseJointVelocitySource);
  p.kalman = estimation::JointKalmanParams::fromConfig(c);
  return p;
}

Walking::Walking(robot::MjModelPtr model, const WalkingParams& p, double control_dt)
    : p_(p),
      dt_(control_dt),
      odometry_(model),
      kalman_(p.kalman, control_dt),
      control_(model, p.control),
      wrench_(p.external_wrench, static_cast<int>(std::lround(p.velocity_window / control_dt)), p.velocity_filter_time,
              control_.ik().totalMass(), control_dt),
      step_timing_(p.step_timing),
      contact_gate_(p.contact_gate),
      control_timing_(control_dt * 1e3) {
  if (p.adjust == AdjustMode::Timing) p_.step_timing.enabled = true;
  generation::SimplePlan standing = generation::planFromStandingPosture(p.planner, model);
  nominal_ = standing.plan;
  if (p.planner_kind == PlannerKind::Mann) {
    if (p.adjust != AdjustMode::None && std::abs(p.mann.generator.mpc_period - p.mpc.sampling_time) > 1e-9) {
      throw io::InputError("generation.mpc_period must equal adjustment.sampling_time (T_MPC)");
    }
    auto mann = std::make_unique<MannNominal>(p.mann, model, standing.plan.posture, standing.start_base, nominal_);
    mann->setWaiting(!p.threaded);
    const double covered = p.mann.generator.horizon - mann->period() - p.mpc.knots * p.mpc.sampling_time;
    if (p.adjust != AdjustMode::None && covered < -1e-9) {
      throw io::InputError("generation.horizon must cover the regeneration period plus the NMPC horizon (" +
                           std::to_string(mann->period() + p.mpc.knots * p.mpc.sampling_time) + " s)");
    }
    source_ = std::move(mann);
  } else {
    source_ = std::make_unique<ScriptedNominal>(standing);
  }
  control_plan_ = nominal_;
  for (int f = 0; f < 2; ++f) {
    control_plan_.feet[f].steps.reserve(nominal_.feet[f].steps.capacity());
    adjustment_offsets_[f].reserve(nominal_.feet[f].steps.capacity());
  }
  control_.reset(standing.start_base, nominal_.posture);
  const Eigen::Vector2d sole = control_.ik().model().soleHalfSize();  // the controller's model
  sole_ = {sole.x(), sole.y()};
  const Eigen::Vector2d& corner = p.mpc.corner_half;
  if (p.adjust != AdjustMode::None && (corner.x() > sole.x() + 1e-9 || corner.y() > sole.y() + 1e-9)) {
    throw io::InputError("adjustment.corner_half_length / corner_half_width must lie within the model's sole (" +
                         std::to_string(sole.x()) + " x " + std::to_string(sole.y()) + " m)");
  }
  arm_ft_[0] = odometry_.frameId("l_arm_ft");
  arm_ft_[1] = odometry_.frameId("r_arm_ft");
  if (p.adjust != AdjustMode::None) {
    adjustment_ = std::make_unique<Adjustment>(
        AdjustmentParams{.mpc = p.mpc,
                         .mode = p.adjust,
                         .feedback_gain = p.feedback_gain,
                         .feedback_filter_time = p.feedback_filter_time,
                         .disturbance = p.disturbance,
                         .threaded = p.threaded,
                         .inject_failures_from = p.inject_failures_from,
                         .inject_failures_for = p.inject_failures_for},
        control_dt, nominal_);
  }
}

int Walking::anchorFoot(double t, const robot::Sensors& sensors) {
  // the foot on the ground; in double support the more loaded one (with hysteresis): the foot about to lift
  // must not stay the anchor while it unloads, or its motion shows up as CoM velocity
  constexpr double kHysteresis = 50;  // N
  const auto& feet = control_plan_.feet;
  const bool on[2] = {feet[0].activeAt(t) >= 0, feet[1].activeAt(t) >= 0};
  if (on[0] != on[1]) return anchor_ = on[0] ? 0 : 1;
  const double fz[2] = {sensors.l_foot.force.z(), sensors.r_foot.force.z()};
  if (fz[1 - anchor_] > fz[anchor_] + kHysteresis) anchor_ = 1 - anchor_;
  return anchor_;
}

void Walking::regenerate(double t) {
  if (!source_->changes(t)) return;  // threaded: a late trajectory is merged when it arrives
  // the NMPC's adjustments of the steps the nominal already had survive its replacement
  for (int f = 0; f < 2; ++f) {
    const auto &C = control_plan_.feet[f].steps, &N = nominal_.feet[f].steps;
    adjustment_offsets_[f].resize(C.size());
    for (size_t i = 0; i < C.size(); ++i) adjustment_offsets_[f][i] = C[i].position - N[i].position;
  }
  if (!source_->update(t, nominal_)) return;
  for (int f = 0; f < 2; ++f) {
    auto& C = control_plan_.feet[f].steps;
    const auto& N = nominal_.feet[f].steps;
    const size_t kept = C.size();
    C.resize(N.size());
    for (size_t i = 0; i < N.size(); ++i) {
      control::Footstep s = N[i];
      if (i < kept && N[i].t_on <= t) {  // on the ground: where it really is
        s.position = C[i].position;
        s.yaw = C[i].yaw;
      } else if (i < kept) {
        s.position += adjustment_offsets_[f][i];
      }
      C[i] = s;
    }
    // a touchdown the step timing brought forward stays where and when it came until the nominal's passes
    AdaptedLanding& early = early_[f];
    if (early.step >= 0 && early.step < static_cast<int>(N.size()) && N[early.step].t_on > t)
      C[early.step] = early.adapted;
    else
      early.step = -1;
  }
  if (!adjustment_) control_plan_.centroidal = nominal_.centroidal;
  control_plan_.posture = nominal_.posture;
  control_plan_.postures = nominal_.postures;
}

void Walking::estimateExternalWrench(const robot::Sensors& s) {
  estimation::WrenchReadings r;
  r.foot_force[0] = s.l_foot.force, r.foot_force[1] = s.r_foot.force;
  r.sole_rotation[0] = odometry_.sole(0).linear(), r.sole_rotation[1] = odometry_.sole(1).linear();
  r.arm_force[0] = s.l_arm.force, r.arm_force[1] = s.r_arm.force;
  for (int k = 0; k < 2; ++k) r.arm_frame[k] = odometry_.frame(arm_ft_[k]);
  r.com = odometry_.com(), r.com_velocity = odometry_.comVelocity();
  const bool settled = s.t >= 0.3, learning = s.t < source_->walkStart() - 0.3;  // standing still: learn the biases
  wrench_.step(r, learning, settled);
  // about the CoM, per unit mass, where the force counts at all
  external_torque_ = wrench_.force().norm() >= p_.disturbance.threshold ? wrench_.torque(r) : Eigen::Vector3d::Zero();
}

void Walking::keepAdaptedTouchdown() {
  const AdaptedLanding& a = adapted_;
  const double after = a.planned.t_on, earlier = a.planned.t_on - a.adapted.t_on;
  const Eigen::Vector2d moved = (a.adapted.position - a.planned.position).head<2>();
  early_[a.foot] = a;
  ++touchdowns_adapted_;
  max_earlier_ = std::max(max_earlier_, earlier);
  max_moved_ = std::max(max_moved_, moved.norm());
  // the scripted nominal too, so the NMPC reads the contact from now on; the network's nominal keeps its own
  // timeline (each generated trajectory continues it)
  const bool scripted = p_.planner_kind == PlannerKind::Simple;
  if (scripted) nominal_.feet[a.foot].steps[a.step].t_on = a.adapted.t_on;
  for (control::Plan* plan : {&nominal_, &control_plan_}) {
    if (plan == &nominal_ && !scripted) continue;
    for (auto& seq : plan->feet) {
      for (control::Footstep& s : seq.steps) {
        if (s.t_on > after) s.t_on -= earlier, s.position.head<2>() += moved;
        if (s.t_off > after && std::isfinite(s.t_off)) s.t_off -= earlier;
      }
    }
  }
}

void Walking::detectTouchdowns(double t, const double fz[2]) {
  if (!out_) return;
  for (int f = 0; f < 2; ++f) {
    auto& seq = control_plan_.feet[f];
    const int next = seq.nextAfter(t);
    if (seq.activeAt(t) >= 0 || next <= 0) continue;
    const control::Footstep planned = seq.steps[next];
    const auto& nominal = nominal_.feet[f].steps;
    const double adjusted = static_cast<size_t>(next) < nominal.size()
                                ? (planned.position - nominal[next].position).head<2>().norm() : 0.0;
    if (contact_gate_.touchdown(out_->feet[f], fz[f], t, seq.steps[next - 1].t_off, adjusted, seq.steps[next]))
      early_[f] = {f, next, planned, seq.steps[next]};
  }
}

void Walking::restoreLanding(double t) {
  if (adapted_.foot < 0) return;
  if (adapted_.adapted.t_on <= t) {  // it has landed: it stays
    keepAdaptedTouchdown();
    last_adapted_.foot = -1;
  } else {
    control_plan_.feet[adapted_.foot].steps[adapted_.step] = adapted_.planned;
  }
  adapted_.foot = -1;
}

void Walking::adaptLanding(double t) {
  if (!p_.step_timing.enabled || t < source_->walkStart()) return;
  auto& feet = control_plan_.feet;
  const int on[2] = {feet[0].activeAt(t), feet[1].activeAt(t)};
  const int f = on[0] < 0 ? 0 : 1, next = feet[f].nextAfter(t);
  const bool single = (on[0] >= 0) != (on[1] >= 0) && next > 0;  // not in double support (or a plan's flight)
  const control::CentroidalSample ref = control_plan_.centroidal.at(t);
  adjustment::StepTimingInput in;
  in.t = t, in.dt = dt_;
  in.omega = std::sqrt(math::kGravity / std::max(ref.com.z() - feet[1 - f].steps[std::max(on[1 - f], 0)].position.z(), 0.3));
  in.com = odometry_.com().head<2>(), in.com_vel = odometry_.comVelocity().head<2>();
  in.dcm_ref = ref.com.head<2>() + ref.com_vel.head<2>() / in.omega;
  in.left_swings = f == 0;
  AdaptedLanding& last = last_adapted_;
  const bool same = single && last.foot == f && last.step == next;
  if (!single || !same || last.adapted.t_on - t > p_.step_timing.freeze_time) {  // frozen shortly before touchdown
    control::Footstep* land = single ? &feet[f].steps[next] : nullptr;
    if (single) {
      in.swing_foot = (out_ ? out_->feet[f].pose.translation() : land->position).head<2>();
      in.lift_off = feet[f].steps[next - 1].t_off;
      if (same) in.latest = last.adapted.t_on;
    }
    const adjustment::StepTimingResult r = step_timing_.step(in, single ? &feet[1 - f].steps[on[1 - f]] : nullptr, land);
    if (!r.adapted) {
      last.foot = -1;
      return;
    }
    control::Footstep adapted = *land;
    adapted.position.head<2>() = r.landing, adapted.t_on = r.t_on;
    const bool small = same && (r.landing - last.adapted.position.head<2>()).norm() < p_.step_timing.hysteresis_position &&
                       std::abs(r.t_on - last.adapted.t_on) < p_.step_timing.hysteresis_time;
    if (!small) last = {f, next, *land, adapted};
  }
  control::Footstep& land = feet[f].steps[next];
  adapted_ = {f, next, land, last.adapted};
  land = last.adapted;
}

void Walking::step(const robot::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) {
  const auto t_start = std::chrono::steady_clock::now();
  const double t = sensors.t;
  restoreLanding(t);
  regenerate(t);
  const double fz[2] = {sensors.l_foot.force.z(), sensors.r_foot.force.z()};
  detectTouchdowns(t, fz);
  contact_gate_.holdLiftOffs(control_plan_.feet, t, dt_, fz);
  posture_ = control_plan_.postureAt(t);
  if (t >= source_->walkStart()) {
    postural_sq_ += (sensors.s - posture_).cwiseAbs2();
    ++postural_samples_;
  }
  const int anchor = anchorFoot(t, sensors);
  const auto& seq = control_plan_.feet[anchor];
  // a plan in which both feet are in the air (a regenerated trajectory can say so) anchors on the anchor's last
  // contact, not on its first one
  const int idx = std::max(seq.lastStartedBy(t), 0);
  odometry_.update(sensors.s, anchor, seq.steps[idx].pose(), sensors.imu_orientation.toRotationMatrix());
  if (tick_ == 0) kalman_.reset(sensors.s);
  kalman_.update(sensors.s);
  const bool kalman = p_.joint_velocity == JointVelocitySource::Kalman;
  odometry_.updateVelocity(dt_, static_cast<int>(std::lround(p_.velocity_window / dt_)), p_.velocity_filter_time,
                           sensors.gyro, kalman ? &kalman_.velocity() : nullptr);
  estimateExternalWrench(sensors);
  double adjustment_ms = 0;
  if (adjustment_) {
    const AdjustmentFeedback fb{odometry_.com(), odometry_.comVelocity(), odometry_.angularMomentum(),
                                wrench_.force(), external_torque_};
    adjustment_ms = adjustment_->step(t, fb, nominal_, control_plan_);
  }
  adaptLanding(t);
  ++tick_;
  const Eigen::Vector3d force[2] = {sensors.l_foot.force, sensors.r_foot.force};
  const Eigen::Vector3d torque[2] = {sensors.l_foot.torque, sensors.r_foot.torque};
  const Eigen::Isometry3d soles[2] = {odometry_.sole(0), odometry_.sole(1)};
  feedback_.zmp_valid = control::measuredZmp(force, torque, soles, sole_, p_.min_foot_force, feedback_.zmp);
  feedback_.com_xy = odometry_.com().head<2>();
  feedback_.feet[0] = {sensors.l_foot.force, sensors.l_foot.torque};
  feedback_.feet[1] = {sensors.r_foot.force, sensors.r_foot.torque};
  feedback_.feet_valid = true;
  feedback_.base = odometry_.base();
  feedback_.base_valid = true;
  out_ = &control_.step(control_plan_, t, feedback_, dt_);
  s_ref = out_->s_ref;
  ds_ref = control_.ik().velocity().tail<robot::kJoints>();
  // the control layer's own time: the tick without the NMPC solve it triggered
  control_timing_.add(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count() -
                      adjustment_ms);
}

void Walking::finish() {
  if (adjustment_) adjustment_->finish();  // the solve in flight at the end counts in the timing
}

void Walking::addTimings(io::TimingTable& t) const {
  t.insert_or_assign("control", control_timing_);
  if (adjustment_) t.insert_or_assign("adjustment", adjustment_->timing());
  source_->addTimings(t);
}

// Every column once, as (name, value) pairs, so that names and values cannot drift apart; the joints' columns
// as (prefix, vector). Before the first tick the values are a default control output's.
template <class Sink>
void Walking::logFields(Sink&& sink) const {
  static const control::ControlOutput kNone{};
  const control::ControlOutput& o = out_ ? *out_ : kNone;
  const auto& r = o.reference;
  sink.field("com_ref_x", r.com.x()), sink.field("com_ref_y", r.com.y()), sink.field("com_ref_z", r.com.z());
  sink.field("com_des_x", o.com_des.x()), sink.field("com_des_y", o.com_des.y());
  sink.field("com_meas_x", feedback_.com_xy.x()), sink.field("com_meas_y", feedback_.com_xy.y());
  sink.field("zmp_ref_x", r.zmp.x()), sink.field("zmp_ref_y", r.zmp.y());
  sink.field("zmp_meas_x", feedback_.zmp_valid ? feedback_.zmp.x() : r.zmp.x());
  sink.field("zmp_meas_y", feedback_.zmp_valid ? feedback_.zmp.y() : r.zmp.y());
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector3d p = o.feet[f].pose.translation();
    sink.field(f == 0 ? "l_foot_des_x" : "r_foot_des_x", p.x());
    sink.field(f == 0 ? "l_foot_des_y" : "r_foot_des_y", p.y());
    sink.field(f == 0 ? "l_foot_des_z" : "r_foot_des_z", p.z());
  }
  sink.field("l_foot_des_yaw", math::yawOf(o.feet[0].pose.linear()));
  sink.field("r_foot_des_yaw", math::yawOf(o.feet[1].pose.linear()));
  sink.field("ik_status", static_cast<double>(o.ik_status));
  const Eigen::Vector3d ext = adjustment_ ? adjustment_->externalForce() : Eigen::Vector3d::Zero();
  sink.field("ext_fx", ext.x()), sink.field("ext_fy", ext.y()), sink.field("ext_fz", ext.z());
  sink.field("obs_fx", wrench_.observed().x()), sink.field("obs_fy", wrench_.observed().y());
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& a = wrench_.armForceWorld(k);
    sink.field(k == 0 ? "l_arm_fx" : "r_arm_fx", a.x());
    sink.field(k == 0 ? "l_arm_fy" : "r_arm_fy", a.y());
    sink.field(k == 0 ? "l_arm_fz" : "r_arm_fz", a.z());
  }
  sink.field("mpc_failed_solves", static_cast<double>(adjustment_ ? adjustment_->failedSolves() : 0));
  sink.joints("posture_", posture_);  // the nominal (postural)
}

std::vector<std::string> Walking::logColumns() const {
  std::vector<std::string> c;
  logFields(ColumnNames{c});
  return c;
}

void Walking::logValues(double* v) const {
  if (!out_) return;
  logFields(ColumnValues{v});
}

void Walking::preview(double t, sim::PlanPreview& out) const {
  out.steps.clear();
  out.com.clear();
  for (int f = 0; f < 2; ++f) {
    const auto &C = control_plan_.feet[f].steps, &N = nominal_.feet[f].steps;
    for (size_t i = 0; i < C.size() && i < N.size(); ++i)
      if (C[i].t_on >= t - 0.5 && C[i].t_on <= t + 3.0)
        out.steps.push_back({C[i].t_on, N[i].yaw, N[i].position.head<2>(), C[i].position.head<2>()});
  }
  for (int k = 0; k <= 25; ++k) out.com.push_back(control_plan_.centroidal.at(t + 0.04 * k).com);
}

void Walking::observe(const robot::TrueState& truth) {
  constexpr long kEvery = 10;          // ticks between samples (50 Hz at the 500 Hz control)
  if (tick_ % kEvery != 0) return;
  const Eigen::Isometry3d& odom = odometry_.base();
  last_drift_m_ = (odom.translation().head<2>() - truth.base_pos.head<2>()).norm();
  last_drift_yaw_ = math::wrapAngle(math::yawOf(odom.linear()) - math::yawOf(truth.base_quat.toRotationMatrix()));
  max_drift_m_ = std::max(max_drift_m_, last_drift_m_);
  max_drift_yaw_ = std::max(max_drift_yaw_, std::abs(last_drift_yaw_));
  const double minute = 60.0 * static_cast<double>(drift_per_minute_.size() + 1);
  if (truth.t >= minute) {
    drift_per_minute_.push_back(
        {{"t_s", minute}, {"position_error_m", last_drift_m_}, {"yaw_error_deg", last_drift_yaw_ * 180 / M_PI}});
  }
  source_->observe(truth);
}

void Walking::addSummary(nlohmann::json& s, const robot::TrueState& end) const {
  s["planner"] = source_->name();
  s["adjust"] = adjustModeName(p_.adjust);
  s["steps"] = source_->steps(control_plan_, end.t);
  s["plan_end_time_s"] = duration();
  const Eigen::Vector2d final_base = source_->finalBase(end.t);
  s["plan_final_base_xy"] = {final_base.x(), final_base.y()};
  s["final_base_error_m"] = (end.base_pos.head<2>() - final_base).norm();
  source_->addSummary(s, end.t);
  s["odometry_drift"] = {{"per_minute", drift_per_minute_},
                         {"final_position_error_m", last_drift_m_},
                         {"final_yaw_error_deg", last_drift_yaw_ * 180 / M_PI},
                         {"max_position_error_m", max_drift_m_},
                         {"max_yaw_error_deg", max_drift_yaw_ * 180 / M_PI}};
  s["ik_failures"] = control_.ik().failures();
  s["ik_fallbacks"] = control_.ik().fallbacks();
  s["swing_replans"] = control_.swingReplans();
  s["solver_failures"] = 0, s["max_step_adjustment_m"] = 0.0, s["max_step_adjustment_at"] = nullptr;
  if (adjustment_) adjustment_->addSummary(s);
  if (p_.step_timing.enabled) {
    s["step_timing"] = {{"touchdowns_adapted", touchdowns_adapted_}, {"max_earlier_s", max_earlier_},
                        {"max_moved_m", max_moved_}, {"qp_failures", step_timing_.failures()}};
  }
  if (p_.contact_gate.enabled()) {
    s["contact_gate"] = {{"early_touchdowns", contact_gate_.touchdowns()}, {"max_earlier_s", contact_gate_.maxEarlier()},
                         {"held_lift_offs", contact_gate_.holds()}, {"max_delay_s", contact_gate_.maxDelay()}};
  }
  nlohmann::json rmse = nlohmann::json::object();
  for (int i = 0; i < robot::kJoints && postural_samples_ > 0; ++i)
    rmse[std::string(robot::kJointNames[i])] = std::sqrt(postural_sq_[i] / static_cast<double>(postural_samples_));
  s["postural_rmse_rad"] = rmse;  // measured joints vs the nominal posture (the network's, with mann), walking
  nlohmann::json steps = nlohmann::json::array();  // every step on the ground by the end: nominal and adjusted
  for (int f = 0; f < 2; ++f) {
    const auto &C = control_plan_.feet[f].steps, &N = nominal_.feet[f].steps;
    for (size_t i = 0; i < C.size() && C[i].t_on <= end.t; ++i) {
      steps.push_back({{"foot", f == 0 ? "left" : "right"},
                       {"t_on", std::isfinite(C[i].t_on) ? nlohmann::json(C[i].t_on) : nlohmann::json()},
                       {"yaw", N[i].yaw},
                       {"nominal", {N[i].position.x(), N[i].position.y()}},
                       {"adjusted", {C[i].position.x(), C[i].position.y()}}});
    }
  }
  s["footsteps"] = steps;
  s["joint_velocity_source"] = p_.joint_velocity == JointVelocitySource::Kalman ? "kalman" : "finite_differences";
  auto pathOrNull = [](const std::filesystem::path& f) { return f.empty() ? nlohmann::json() : nlohmann::json(f.string()); };
  s["kalman_tuning"] = {{"file", pathOrNull(p_.kalman.tuning)}, {"history", pathOrNull(p_.kalman.tuning_history)}};
}

}  // namespace stylewalk::walking
