#include "stylewalk/walking/Runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <initializer_list>
#include <iomanip>
#include <optional>
#include <sstream>
#include <thread>

#include "stylewalk/io/Files.hpp"
#include "stylewalk/io/Progress.hpp"
#include "stylewalk/io/TickLog.hpp"
#include "stylewalk/io/Worker.hpp"
#include "stylewalk/walking/LogColumns.hpp"
#include "stylewalk/math/SO3.hpp"

namespace stylewalk::walking {

namespace {

// Every column the runner fills, once, as sink.field(name, value) and sink.joints(prefix, q)
// (walking/LogColumns.hpp; plant nullptr: the names, with zeros). The soles' columns follow; the SlipMeter fills them.
template <class Sink>
void rowFields(const sim::Plant* plant, const robot::JointVector& ref, Sink&& sink) {
  static const robot::TrueState kNoTruth{};
  static const robot::Sensors kNoSensors{};
  static const Eigen::Vector3d kNoPush = Eigen::Vector3d::Zero();
  const robot::TrueState& t = plant ? plant->truth() : kNoTruth;
  const robot::Sensors& s = plant ? plant->sensors() : kNoSensors;
  const auto vec = [&](std::initializer_list<const char*> names, const Eigen::Vector3d& v) {
    int k = 0;
    for (const char* n : names) sink.field(n, v[k++]);
  };
  sink.field("t", t.t);
  vec({"base_x", "base_y", "base_z"}, t.base_pos);
  sink.field("base_qw", t.base_quat.w()), sink.field("base_qx", t.base_quat.x());
  sink.field("base_qy", t.base_quat.y()), sink.field("base_qz", t.base_quat.z());
  sink.joints("s_", t.s);
  sink.joints("sref_", ref);
  vec({"com_x", "com_y", "com_z"}, t.com);
  vec({"comvel_x", "comvel_y", "comvel_z"}, t.com_vel);
  vec({"l_contact_fx", "l_contact_fy", "l_contact_fz"}, t.l_contact_force);
  sink.field("l_contacts", t.l_contacts);
  vec({"l_foot_ft_fx", "l_foot_ft_fy", "l_foot_ft_fz"}, s.l_foot.force);
  vec({"l_foot_ft_tx", "l_foot_ft_ty", "l_foot_ft_tz"}, s.l_foot.torque);
  vec({"r_contact_fx", "r_contact_fy", "r_contact_fz"}, t.r_contact_force);
  sink.field("r_contacts", t.r_contacts);
  vec({"r_foot_ft_fx", "r_foot_ft_fy", "r_foot_ft_fz"}, s.r_foot.force);
  vec({"r_foot_ft_tx", "r_foot_ft_ty", "r_foot_ft_tz"}, s.r_foot.torque);
  vec({"push_fx", "push_fy", "push_fz"}, plant ? plant->pushForce() : kNoPush);
  sink.field("fallen", plant && plant->fallen() ? 1.0 : 0.0);
}

std::vector<std::string> logColumns() {
  std::vector<std::string> c;
  rowFields(nullptr, robot::JointVector::Zero(), ColumnNames{c});
  for (auto side : {"l", "r"})
    for (auto a : {"x", "y", "z", "yaw", "tilt"}) c.push_back(std::string(side) + "_sole_" + a);
  return c;
}

void fillRow(const sim::Plant& plant, const robot::JointVector& ref, std::vector<double>& r) {
  rowFields(&plant, ref, ColumnValues{r.data()});
}

// Slip of each foot while it carries weight (true state), over every stance, also one on an edge or a corner:
// the largest horizontal distance the sole's lowest corner has moved from where that corner was when the stance
// began (a foot rolling onto its toe or heel edge keeps that edge's corners, so rolling is not slip; a pivot
// or a slide moves them), and the largest turn of the sole's yaw within a stance.
class SlipMeter {
 public:
  explicit SlipMeter(robot::RobotModel& kin) : kin_(kin), soles_{kin_.frame("l_sole"), kin_.frame("r_sole")} {
    const Eigen::Vector2d r = kin_.soleHalfSize();
    for (int c = 0; c < 4; ++c) corner_[c] = {(c & 1 ? -1 : 1) * r.x(), (c & 2 ? -1 : 1) * r.y(), 0};
  }
  // Writes x, y, z, yaw, tilt (angle of the sole normal from vertical) of both true soles.
  void update(const robot::TrueState& t, double* out, bool measure) {
    kin_.setState(t.base_pos, t.base_quat, t.s);
    const int contacts[2] = {t.l_contacts, t.r_contacts};
    const double fz[2] = {t.l_contact_force.z(), t.r_contact_force.z()};
    for (int k = 0; k < 2; ++k) {
      const Eigen::Isometry3d H = kin_.framePose(soles_[k]);
      const double yaw = std::atan2(H.linear()(1, 0), H.linear()(0, 0));
      out[5 * k] = H.translation().x(), out[5 * k + 1] = H.translation().y(), out[5 * k + 2] = H.translation().z();
      out[5 * k + 3] = yaw;
      out[5 * k + 4] = std::acos(std::clamp(H.linear()(2, 2), -1.0, 1.0));
      const bool stance = measure && contacts[k] >= 1 && fz[k] > kMinStanceForce;
      int low = 0;
      Eigen::Vector3d w[4];
      for (int c = 0; c < 4; ++c) {
        w[c] = H * corner_[c];
        if (w[c].z() < w[low].z()) low = c;
      }
      if (stance && !in_stance_[k]) {
        for (int c = 0; c < 4; ++c) start_[k][c] = w[c].head<2>();
        start_yaw_[k] = yaw;
      }
      if (stance) {
        max_slip_ = std::max(max_slip_, (w[low].head<2>() - start_[k][low]).norm());
        max_yaw_slip_ = std::max(max_yaw_slip_, std::abs(math::wrapAngle(yaw - start_yaw_[k])));
      }
      in_stance_[k] = stance;
    }
  }
  double maxSlip() const { return max_slip_; }
  double maxYawSlip() const { return max_yaw_slip_; }  // rad

 private:
  static constexpr double kMinStanceForce = 50.0;  // N
  robot::RobotModel& kin_;  // kinematics of the true state
  robot::Frame soles_[2];
  Eigen::Vector3d corner_[4];  // the sole's corners in its frame
  bool in_stance_[2] = {false, false};
  Eigen::Vector2d start_[2][4];
  double start_yaw_[2] = {0, 0};
  double max_slip_ = 0, max_yaw_slip_ = 0;
};

// The first landing after a push (either foot) and how far its adjustment (adjusted - nominal) went along the
// push's horizontal world force `force`, m; null when no footstep lands after it.
nlohmann::json nextStepAlongPush(const nlohmann::json& footsteps, double t_push, const Eigen::Vector3d& force) {
  const nlohmann::json* next = nullptr;
  for (const auto& f : footsteps)
    if (!f.at("t_on").is_null() && f.at("t_on").get<double>() > t_push &&
        (!next || f.at("t_on").get<double>() < next->at("t_on").get<double>()))
      next = &f;
  if (!next) return nullptr;
  const auto &a = next->at("adjusted"), &n = next->at("nominal");
  const Eigen::Vector2d u = force.head<2>().normalized();
  const double towards =
      (a[0].get<double>() - n[0].get<double>()) * u.x() + (a[1].get<double>() - n[1].get<double>()) * u.y();
  return {{"foot", next->at("foot")}, {"t_on", next->at("t_on")}, {"towards_push_m", towards}};
}


// What a run measures of the true motion, tick by tick (the summary's contact, slip, drift, limit and
// joint-velocity figures).
class RunMetrics {
 public:
  RunMetrics(const sim::Plant& plant, double settle_s)
      : kinematics_(plant.model()),
        slip_(kinematics_),
        base0_(plant.truth().base_pos),
        com0_(plant.truth().com),
        t0_(plant.time()),
        settle_s_(settle_s) {}
  // Before the plant's step: the controller's joint velocity estimates against the true ones.
  void velocities(const sim::Plant& plant, const Controller::JointVelocityEstimates& e) {
    if (!e.kalman || !e.finite_differences || plant.time() - t0_ < settle_s_ || plant.fallen()) return;
    velocity_sq_[0] += (*e.kalman - plant.truth().ds).squaredNorm();
    velocity_sq_[1] += (*e.finite_differences - plant.truth().ds).squaredNorm();
    velocity_samples_ += robot::kJoints;
  }
  // After it: `ref` was commanded; the true soles' columns go to `soles` (SlipMeter::update).
  void tick(const sim::Plant& plant, const robot::JointVector& ref, double* soles) {
    const robot::TrueState& t = plant.truth();
    slip_.update(t, soles, !plant.fallen());
    limit_violations_ += ((ref - kinematics_.jointLower()).minCoeff() < -1e-9 ||
                          (kinematics_.jointUpper() - ref).minCoeff() < -1e-9);
    if (ticks_++ > 0 && t.t - t0_ >= settle_s_) {  // the joint references' largest change in one tick
      const double step = (ref - last_ref_).cwiseAbs().maxCoeff();
      if (step > max_ref_step_) max_ref_step_ = step, max_ref_step_t_ = t.t;
    }
    last_ref_ = ref;
    max_com_drift_ = std::max(max_com_drift_, (t.com - com0_).head<2>().norm());
    if (t.t - t0_ >= settle_s_ && !plant.fallen()) {
      min_contacts_[0] = std::min(min_contacts_[0], t.l_contacts);
      min_contacts_[1] = std::min(min_contacts_[1], t.r_contacts);
    }
  }
  void addTo(nlohmann::json& s, const robot::TrueState& end) const {
    s["distance_m"] = (end.base_pos - base0_).head<2>().norm();
    s["com_drift_xy_m"] = (end.com - com0_).head<2>().norm();
    s["max_com_drift_xy_m"] = max_com_drift_;
    s["min_foot_contacts"] = {{"left", min_contacts_[0] == kNone ? 0 : min_contacts_[0]},
                              {"right", min_contacts_[1] == kNone ? 0 : min_contacts_[1]}};
    s["max_stance_slip_m"] = slip_.maxSlip();
    s["max_stance_yaw_slip_deg"] = slip_.maxYawSlip() * 180 / M_PI;
    s["joint_limit_violations"] = limit_violations_;
    s["max_joint_reference_step"] = {{"rad", max_ref_step_}, {"t_s", max_ref_step_t_}};
    if (velocity_samples_ > 0) {
      const double kf = std::sqrt(velocity_sq_[0] / velocity_samples_), fd = std::sqrt(velocity_sq_[1] / velocity_samples_);
      s["joint_velocity_rmse_rad_s"] = {{"kalman", kf}, {"finite_differences", fd}, {"ratio", kf / fd}};
    }
  }

 private:
  static constexpr int kNone = 1 << 20;  // no sample yet
  robot::RobotModel kinematics_;  // of the true state
  SlipMeter slip_;
  Eigen::Vector3d base0_, com0_;
  double t0_, settle_s_;
  double max_com_drift_ = 0;
  int min_contacts_[2] = {kNone, kNone};
  long limit_violations_ = 0;
  long ticks_ = 0;
  robot::JointVector last_ref_ = robot::JointVector::Zero();
  double max_ref_step_ = 0, max_ref_step_t_ = 0;  // rad, s
  double velocity_sq_[2] = {0, 0};  // squared joint velocity errors of the estimates (kalman, finite differences)
  long velocity_samples_ = 0;
};

// The control loop's SCHED_FIFO priority in realtime runs: above every ordinary thread, below the kernel's
// threaded interrupt handlers (50), which must keep serving the machine.
constexpr int kControlFifoPriority = 40;

// Realtime runs: each tick starts at its wall-clock slot; a late tick is followed by the next one at once.
class Pacer {
 public:
  explicit Pacer(double dt) : dt_(dt), wall0_(std::chrono::steady_clock::now()) {}
  void waitForSlot(long k) {  // after tick k
    const auto slot_end = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>((k + 1) * dt_));
    const double lag = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - slot_end).count();
    if (lag > 0) ++late_ticks_, max_lag_ms_ = std::max(max_lag_ms_, lag);
    std::this_thread::sleep_until(slot_end);
  }
  nlohmann::json summary() const { return {{"late_ticks", late_ticks_}, {"max_ms", max_lag_ms_}}; }

 private:
  double dt_;
  std::chrono::steady_clock::time_point wall0_;
  double max_lag_ms_ = 0;  // how far a tick ended after its slot
  long late_ticks_ = 0;
};

// The pushes of a run as summary.json lists them. A push is survived when the robot has not fallen
// kSurvivalWindow after it ended, or by the run's planned end if that comes first, and the run got that far (an
// interrupted run judges no push it did not see through).
constexpr double kSurvivalWindow = 10.0;  // s
nlohmann::json pushSummary(const sim::Plant& plant, const std::vector<sim::Push>& given, double t_planned_end,
                           double t_end_of_run) {
  nlohmann::json pushes = nlohmann::json::array();
  for (const auto& p : given) {
    const double t_end = p.t_s + p.duration_s;
    const double t_judge = std::max(std::min(t_end + kSurvivalWindow, t_planned_end), t_end);
    const bool applied = t_end_of_run > p.t_s, seen = plant.fallen() || t_end_of_run >= t_judge - 0.5 * plant.params().control_dt;
    pushes.push_back({{"t_s", p.t_s},
                      {"force_n", p.force_n},
                      {"duration_s", p.duration_s},
                      {"dir_deg", p.dir_deg},
                      {"body", p.body},
                      {"label", p.label},
                      {"applied", applied},
                      {"survived", applied && seen && !(plant.fallen() && plant.fallTime() <= t_judge)},
                      {"observed_after_s", std::clamp(t_end_of_run - t_end, 0.0, t_judge - t_end)}});
  }
  return pushes;
}

// The per-layer timings and their deadline misses (null: the layer did not run).
void addTimings(nlohmann::json& s, const io::TimingTable& timing) {
  const nlohmann::json timings = io::summarize(timing);
  nlohmann::json misses = nlohmann::json::object();
  for (const char* layer : {"control", "adjustment", "generation"})
    misses[layer] = timings.contains(layer) ? timings[layer]["deadline_misses"] : nlohmann::json(nullptr);
  s["timing"] = timings;
  s["deadline_misses"] = misses;
}

// "s, rtf R, pushes N/M[, FELL at T s]": the progress line's note.
std::string progressNote(const sim::Plant& plant, const std::vector<sim::Push>& pushes, double t0,
                         std::chrono::steady_clock::time_point wall0) {
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const auto pushed = std::count_if(pushes.begin(), pushes.end(), [&](const sim::Push& p) { return p.t_s < plant.time(); });
  std::ostringstream note;
  note << "s, rtf " << std::fixed << std::setprecision(2) << (wall_s > 0 ? (plant.time() - t0) / wall_s : 0.0)
       << ", pushes " << pushed << "/" << pushes.size();
  if (plant.fallen()) note << ", FELL at " << std::setprecision(1) << plant.fallTime() << " s";
  return note.str();
}

}  // namespace

std::vector<std::string> runLogColumns(const Controller& controller) {
  std::vector<std::string> columns = logColumns();
  for (auto& c : controller.logColumns()) columns.push_back(c);
  return columns;
}

nlohmann::json run(sim::Plant& plant, Controller& controller, const RunOptions& o) {
  const size_t first_push = plant.pushCount();
  std::vector<sim::Push> pushes = o.pushes, new_pushes;
  for (const auto& p : pushes) plant.addPush(p);  // validates body names before any output exists
  io::ensureDirectory(o.out);
  const std::vector<std::string> columns = runLogColumns(controller);
  const size_t own_columns = logColumns().size();
  io::TickLog log(o.out / "log.csv", columns);
  std::vector<double> row(columns.size());
  const size_t sole_columns = std::find(columns.begin(), columns.end(), "l_sole_x") - columns.begin();
  RunMetrics metrics(plant, o.settle_s);
  const double dt = plant.params().control_dt;
  io::TimingTable timing;
  timing.emplace("control", io::TimingStats(dt * 1e3));
  robot::JointVector ref = plant.truth().s, ref_vel = robot::JointVector::Zero();

  std::optional<io::RealtimePriority> fifo;  // paced runs: no other thread of the stack delays a tick
  if (o.realtime) fifo.emplace(kControlFifoPriority);
  const double t0 = plant.time();
  const auto wall0 = std::chrono::steady_clock::now();
  Pacer pacer(dt);
  const long ticks = std::lround(o.duration_s / dt);
  const long log_every = std::max(1L, std::lround(1.0 / (o.log_rate_hz * dt)));
  io::ProgressBar bar(o.progress, o.command, static_cast<int>(std::ceil(o.duration_s)));
  int interrupted = 0;
  for (long k = 0; k < ticks; ++k) {
    if (o.interrupt && (interrupted = o.interrupt->load()) != 0) break;
    if (o.progress && k % 250 == 0) bar.update(static_cast<int>(plant.time() - t0), progressNote(plant, pushes, t0, wall0));
    if (o.before_tick) {
      o.before_tick(plant, new_pushes);
      for (const auto& p : new_pushes) plant.addPush(p), pushes.push_back(p);
      new_pushes.clear();
    }
    {
      io::ScopedTimer timer(timing.at("control"));
      controller.step(plant.sensors(), ref, ref_vel);
    }
    metrics.velocities(plant, controller.jointVelocityEstimates());
    plant.step(ref, ref_vel);
    fillRow(plant, ref, row);
    if (!plant.fallen()) controller.observe(plant.truth());  // the metrics end at a fall
    metrics.tick(plant, ref, row.data() + sole_columns);
    if (k % log_every == 0) {
      controller.logValues(row.data() + own_columns);
      log.row(row);
      if (o.after_row) o.after_row(plant, row);
    }
    if (plant.fallen() && plant.time() - plant.fallTime() >= o.stop_after_fall_s) break;
    if (o.realtime) pacer.waitForSlot(k);
  }
  controller.finish();
  bar.finish(static_cast<int>(plant.time() - t0), progressNote(plant, pushes, t0, wall0));
  log.commit();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  // the summary
  const robot::TrueState& end = plant.truth();
  const double sim_time = plant.time() - t0;
  nlohmann::json s = {
      {"command", o.command},
      {"fell", plant.fallen()},
      {"fall_time_s", plant.fallen() ? nlohmann::json(plant.fallTime()) : nlohmann::json(nullptr)},
      {"sim_time_s", sim_time},
      {"wall_time_s", wall},
      {"realtime_factor", wall > 0 ? sim_time / wall : 0.0},
      {"pushes", pushSummary(plant, pushes, t0 + o.duration_s, t0 + sim_time)},
      {"realtime", o.realtime},
      {"log", "log.csv"},
      {"log_rate_hz", 1.0 / (static_cast<double>(log_every) * dt)},
      {"log_mb_per_min", sim_time > 0 ? static_cast<double>(std::filesystem::file_size(o.out / "log.csv")) / 1e6 /
                                            (sim_time / 60.0)
                                      : 0.0},
  };
  metrics.addTo(s, end);
  controller.addTimings(timing);
  addTimings(s, timing);
  if (o.realtime) {
    s["realtime_lag"] = pacer.summary();
    s["realtime_lag"]["control_thread_fifo_priority"] =
        fifo->granted() ? nlohmann::json(kControlFifoPriority) : nlohmann::json(nullptr);
  }
  if (interrupted) s["interrupted"] = {{"signal", interrupted}, {"at_s", plant.time()}};
  controller.addSummary(s, end);
  for (size_t i = 0; i < pushes.size() && s.contains("footsteps"); ++i)
    if (const Eigen::Vector3d& f = plant.pushForceWorld(first_push + i); f.head<2>().norm() > 0)
      s["pushes"][i]["next_step"] = nextStepAlongPush(s["footsteps"], pushes[i].t_s, f);
  s.update(o.extra);
  io::writeFileAtomically(o.out / "summary.json", s.dump(2) + "\n");
  return s;
}

}  // namespace stylewalk::walking
