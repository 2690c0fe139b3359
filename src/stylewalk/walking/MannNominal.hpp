#pragma once
// The nominal plan of `stylewalk walk --planner mann` (paper III-E, C2 and C3 inside the walking stack):
// standing until start_time, then one generated trajectory every delta_DNN, each from the state at the merge
// index of the previous one. The generation runs in its own thread (AsyncMannGenerator): the next trajectory is
// requested as soon as the current one arrives, with the joystick held at that moment, and collected when it is
// due, so a lockstep run stays deterministic. Each trajectory, resampled at T_MPC, replaces the future of the
// nominal plan; its footsteps keep their indices (the NMPC and the control layer index the steps of both plans
// alike), and the steps already on the ground keep their times.
#include <filesystem>
#include <string>

#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/io/Timing.hpp"
#include "stylewalk/robot/RobotModel.hpp"
#include "stylewalk/walking/NominalSource.hpp"

namespace stylewalk::walking {

std::filesystem::path defaultMannModelPath();  // models/mann/default.mann

struct MannPlannerParams {
  std::filesystem::path model = defaultMannModelPath();  // .mann file
  std::string joystick = "forward";  // a preset (forward, left, right, backward, stop) or a schedule TOML file
  double start_time = 1.5;           // s standing before the network runs (the estimator learns its biases)
  double duration = 20.0;            // s of the whole walk (the run's default --duration)
  // m: the CoM lowers to this while standing and then keeps it (the authors overwrite the generated CoM height
  // with 0.70 m; the network's standing CoM is the initial posture's, above the NMPC's CBF band)
  double com_height = 0.70;
  // s: once the network stands (both feet down, no lift-off left in its trajectory) the CoM and ZMP references
  // move to the midpoint of the feet over this time after the last touchdown (0 = keep the network's). The
  // network stops with its weight on one foot (the CoM 4 cm from one foot, 20 cm from the other); the stiff robot
  // then stood on one edge and fell in --realtime runs.
  double standing_centre_time = 1.0;
  generation::MannGeneratorParams generator;  // keys generation.*
  static MannPlannerParams fromConfig(io::Config& c);  // keys planner.mann.* and generation.*
};

class MannNominal final : public NominalSource {
 public:
  // Standing still in `posture` with the base at `base` until p.start_time; `plan` receives the standing plan.
  MannNominal(const MannPlannerParams& p, const robot::MjModelPtr& model, const robot::JointVector& posture,
              const Eigen::Isometry3d& base, control::Plan& plan);
  MannNominal(const MannNominal&) = delete;
  MannNominal& operator=(const MannNominal&) = delete;

  const char* name() const override { return "mann"; }
  double walkStart() const override { return p_.start_time; }
  double duration() const override { return p_.duration; }
  bool changes(double t) override { return due(t) && ready(); }
  // At (or after) the next regeneration time: the new trajectory replaces the future of `plan`. True if it did.
  bool update(double t, control::Plan& plan) override;
  int steps(const control::Plan& control, double t) const override;  // touchdowns of `control` up to t
  Eigen::Vector2d finalBase(double t) const override { return baseAt(t).head<2>(); }
  void observe(const robot::TrueState& truth) override;  // how the robot followed the joystick
  bool command(double t, const generation::JoystickInput& in, double ramp) override {
    joystick_.set(std::max(0.0, t - p_.start_time), in, ramp);  // the schedule's time starts with the network
    return true;
  }
  const std::vector<std::string>& styles() override { return generator_.generator().styles(); }
  void addSummary(nlohmann::json& s, double t_end) const override;  // "mann", "joystick_schedule", "tracking"
  void addTimings(io::TimingTable& t) const override { t.insert_or_assign("generation", timing_); }

  bool due(double t) const { return t >= next_t_ - 1e-9; }  // a regeneration is due at t
  // The due trajectory can be merged now: always when waiting (lockstep: update() waits for the thread, so a run
  // is deterministic); otherwise only once the thread has it (threaded: a late trajectory arrives late).
  bool ready() { return waiting_ || generator_.ready(); }
  void setWaiting(bool wait) { waiting_ = wait; }
  // computation time of each generated trajectory (the thread's), deadline delta_DNN
  const io::TimingStats& timing() const { return timing_; }
  double period() const { return schedule_.period; }
  int regenerations() const { return regenerations_; }
  const generation::JoystickSchedule& joystick() const { return joystick_; }
  // The generated base position at t (from the latest trajectory; held beyond it).
  Eigen::Vector3d baseAt(double t) const;

 private:
  void merge(const control::Plan& traj, control::Plan& plan) const;
  void planStanding(const Eigen::Vector3d& com0, control::Plan& plan) const;
  void centreStandingCom(control::Plan& plan) const;

  MannPlannerParams p_;
  generation::JoystickSchedule joystick_;
  generation::AsyncMannGenerator generator_;
  generation::RegenerationSchedule schedule_;
  std::vector<generation::GeneratedKnot> knots_;  // the latest trajectory's
  double next_t_ = 0;
  int regenerations_ = 0;
  bool waiting_ = true;
  io::TimingStats timing_;
  generation::CommandTracker tracking_;
  robot::RobotModel truth_kinematics_;  // the true soles, whose mean yaw is the heading
  robot::Frame truth_soles_[2];
};

}  // namespace stylewalk::walking
