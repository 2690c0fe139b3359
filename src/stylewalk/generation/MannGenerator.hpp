#pragma once
// Trajectories over a horizon from the autoregressive MANN (paper III-E):
//  C1  contacts by the Schmitt trigger on each foot's lowest corner, contact poses by kinematics with the
//      height zeroed; CoM and angular momentum by kinematics (Autoregression); positions scaled in space by
//      gamma (eq. scaling: CoM step to step, contacts footstep to footstep of the same foot) and the time by
//      eta (a network step of T_DNN lasts eta T_DNN; velocities and angular momentum divided by eta);
//  C2  the network iterated over the horizon with the joystick held, the state stored at every knot, the next
//      trajectory generated every delta_DNN from the state at the merge index (MannPlanner; AsyncMannGenerator
//      runs the generation in its own thread);
//  C3  the knots resampled at T_MPC into control::Plan (toPlan).
#include <array>
#include <memory>
#include <vector>

#include "stylewalk/control/Plan.hpp"
#include "stylewalk/generation/Autoregression.hpp"
#include "stylewalk/generation/CommandTracking.hpp"
#include "stylewalk/generation/MannSchedule.hpp"
#include "stylewalk/io/Worker.hpp"

namespace stylewalk::generation {

struct MannGeneratorParams {
  double spatial_scaling = 0.6;  // gamma (the paper's MPC experiment; 0.7 in its RHP experiment)
  double time_scaling = 3.0;     // eta
  double horizon = 2.4;          // s of robot time per generated trajectory (the authors: 0.8 s x eta)
  double mpc_period = 0.05;      // s, T_MPC: regeneration period delta_DNN and resampling (C2, C3)
  AutoregressionParams autoregression;
  // The authors' 0.02 / 0.02 m split and missed steps of our retargeted motion: its swing foot clears the
  // ground by 1-3 cm, with a dip to about 1 cm mid-swing. 2 mm to land, 15 mm to lift, held 0.04 s each; and
  // a sole sliding faster than 0.9 m/s lifts, one slower than 0.45 m/s lands (network time: its stance feet
  // slide at most 0.2 m/s, its swings 1.5-3 m/s, and some swings clear the ground by less than 15 mm).
  ContactTriggerParams contacts{0.002, 0.015, 0.04, 0.04, 0.9, 0.45};
  // eq. scaling of the footsteps. PerFoot: each foot's displacement from its own last contact (the paper; in a
  // turn the feet's paths are arcs of different radii, so scaling each about its own start draws the feet
  // together until they collide). Relative: the landing relative to the other foot's contact, in the two feet's
  // mean heading, with the forward part scaled and the sideways part (the feet's separation) kept.
  enum class FootstepScaling { PerFoot, Relative } footstep_scaling = FootstepScaling::Relative;
  // Either scaling: the landing at least this far sideways (m, sole centres, in the two feet's mean heading)
  // from the other foot's contact. A human walk can put the feet near one line (feminine: 6-8 cm apart at gamma
  // 0.6); the robot's 10 cm wide feet then touch, and its lateral support is a strip. 0: the network's.
  double min_step_width = 0;
  // A swing that lands within both of these of where it lifted off, or sooner than min_swing_time, is no step:
  // the foot stays in contact (the network shuffles in place while it shifts its weight, and snaps its feet in
  // its first steps from standing). 0, 0, 0: every swing is a step.
  double min_step_length = 0.05;  // m, sole origin, the network's kinematics
  double min_step_yaw = 0.15;     // rad
  double min_swing_time = 0.1;    // s of network time
  // Stops: network steps per knot once a stop command's network is slower than stop_speed (m/s, network time),
  // until it stands or walks again (1: none). The mocap holds almost no stops, and the network's are slow: its
  // closing step takes up to 0.8 s of network time, 2.5 s of robot time at eta 3.
  int stop_speedup = 2;
  double stop_speed = 0.5;
  JoystickParams joystick;
  // the style walked: one of a style-conditioned model's (mannStyles), or "normal" for a model of one style
  std::string style = kDefaultStyle;
  // what each command should give (the tracking's reference: `stylewalk dataset` writes it); empty: none
  std::filesystem::path command_reference = defaultCommandReferencePath();
  static MannGeneratorParams fromConfig(io::Config& c);  // keys generation.*
  void validate() const;                                 // throws io::InputError naming the key
  double knotPeriod() const { return time_scaling * kNetworkPeriod; }  // s of robot time
  int steps() const;                                     // network steps per horizon
};

// The tracking of a run with these parameters: its gamma and eta, the command reference read (InputError).
TrackingParams trackingParams(const MannGeneratorParams& p);

// Everything C2 needs to restart a trajectory from a knot: the network's state, the contact triggers,
// the last contact of each foot and the scaled positions.
struct GenerationState {
  AutoregressiveState net;
  std::array<ContactTrigger, 2> trigger{ContactTrigger(ContactTriggerParams{}), ContactTrigger(ContactTriggerParams{})};
  std::array<control::Footstep, 2> contact;  // the last contact of each foot, scaled (t_off = inf while on)
  std::array<Eigen::Vector3d, 2> contact_nominal{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), base = Eigen::Vector3d::Zero();  // scaled, world
  double t = 0;  // s, robot time
  bool stopping = false;  // the knot that ended here was a sped-up stop's (MannGeneratorParams::stop_speedup)
  bool inContact(int foot) const { return trigger[foot].inContact(); }
};

// One knot of a generated trajectory (robot time, scaled positions).
struct GeneratedKnot {
  double t = 0;
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond base_orientation = Eigen::Quaterniond::Identity();
  robot::JointVector s = robot::JointVector::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();  // per unit mass, m^2/s
  std::array<bool, 2> contact{true, true};
  double joint_limit_excess = 0;  // rad, before clamping
};

struct GeneratedTrajectory {
  std::vector<GeneratedKnot> knots;    // every eta T_DNN from knots[0].t; knot 0 is the start state
  std::vector<GenerationState> states;  // the state at every knot (C2)
  std::array<control::ContactSequence, 2> feet;  // contacts from the one before the start to the horizon
};

class MannTrajectoryGenerator {
 public:
  MannTrajectoryGenerator(MannWeights weights, const robot::MjModelPtr& model, const MannGeneratorParams& p,
                          const std::string& origin = "model");
  // Standing still in posture s with the base at `base`, at robot time t.
  GenerationState initialState(const robot::JointVector& s, const Eigen::Isometry3d& base, double t = 0);
  // One horizon from x0 with the joystick held; `out` is reused (no allocation once it has its size).
  void generate(const GenerationState& x0, const JoystickInput& joystick, GeneratedTrajectory& out);
  const MannGeneratorParams& params() const { return p_; }
  const std::vector<std::string>& styles() const { return net_.styles(); }  // empty: one style
  // Throws io::InputError listing the model's styles when it does not walk `name`.
  void checkStyle(const std::string& name) const { net_.styleWeights(name); }

 private:
  // one knot: stop_speedup network steps while x is stopping, else one
  void advance(GenerationState& x, const DesiredTrajectory& d, bool stop,
               std::array<control::ContactSequence, 2>& feet);
  void networkStep(GenerationState& x, const DesiredTrajectory& d, std::array<control::ContactSequence, 2>& feet,
                   double dt);
  Eigen::Vector3d scaledFootstep(const GenerationState& x, int foot, const Eigen::Vector3d& nominal, double yaw) const;

  MannGeneratorParams p_;
  MannAutoregression net_;
};

// C3: the trajectory resampled every T_MPC over its horizon, with the ZMP of the linear inverted pendulum; the
// joints at every sample in `postures` (`posture`: those of the first knot).
control::Plan toPlan(const GeneratedTrajectory& traj, double mpc_period);

// C2 in lockstep: the first trajectory from the initial state, then each next one from the state at the
// merge index of the previous, every delta_DNN.
class MannPlanner {
 public:
  MannPlanner(MannTrajectoryGenerator& generator, GenerationState initial);
  const GeneratedTrajectory& next(const JoystickInput& joystick);
  const RegenerationSchedule& schedule() const { return schedule_; }
  // The state the next trajectory starts from.
  const GenerationState& restartState() const { return start_; }

 private:
  MannTrajectoryGenerator& gen_;
  RegenerationSchedule schedule_;
  GenerationState start_;
  GeneratedTrajectory traj_;
};

// The generation in its own thread: request() hands it a start state and a joystick input and returns at
// once; result() waits for that trajectory. One request at a time.
class AsyncMannGenerator {
 public:
  AsyncMannGenerator(MannWeights weights, const robot::MjModelPtr& model, const MannGeneratorParams& p);
  // waits for the previous trajectory, then hands the next one over (x0 and joystick are copied first)
  void request(const GenerationState& x0, const JoystickInput& joystick);
  const GeneratedTrajectory& result();  // valid until the next request (waits for it)
  bool ready() { return worker_.idle(); }  // the requested trajectory is done (result() would not wait)
  double lastMs() { return worker_.lastMs(); }  // computation time of the trajectory result() returned, ms
  // the generator itself: the owner's only while no trajectory is being generated
  MannTrajectoryGenerator& generator() { return gen_; }

 private:
  MannTrajectoryGenerator gen_;
  GenerationState x0_;
  JoystickInput joystick_;
  GeneratedTrajectory out_;
  io::Worker worker_;  // last: its thread starts once the rest exists (the hand-over protocol: io/Worker.hpp)
};

}  // namespace stylewalk::generation
