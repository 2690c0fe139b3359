#pragma once
// The simulated robot: MuJoCo physics at `physics_dt`, joint position references taken every `control_dt`,
// noisy sensor readings for the controller and the true state for evaluation. It knows no controller.
#include <random>
#include <vector>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/RobotModel.hpp"
#include "stylewalk/robot/State.hpp"
#include "stylewalk/sim/Push.hpp"

namespace stylewalk::sim {

// Sensor noise. Defaults: a 14-bit absolute joint encoder, F/T and IMU figures of small industrial sensors.
struct NoiseParams {
  double encoder_resolution_rad = 3.835e-4;  // 2 pi / 2^14
  double encoder_std_rad = 1e-4;             // white noise before quantisation
  double ft_force_std_n = 0.5;
  double ft_torque_std_nm = 0.02;
  double ft_force_bias_n = 1.0;              // std of a constant bias drawn per sensor at reset
  double ft_torque_bias_nm = 0.05;
  double gyro_std_rads = 0.005;
  double acc_std_ms2 = 0.05;
  double orientation_std_rad = 0.002;

  static NoiseParams none() { return {0, 0, 0, 0, 0, 0, 0, 0, 0}; }
};

// The plant's robot where it differs from the controller's model (robustness under model mismatch): the
// controller keeps the nominal model, the physics runs this one.
struct ModelMismatch {
  std::filesystem::path model;     // another MJCF for the plant ("": the controller's)
  double torso_mass_scale = 1.0;   // mass and inertia of torso_1, torso_2 and chest
  double friction = 0.0;           // sliding friction of the feet and the ground (0: the model's)
  double foot_length_scale = 1.0;  // the feet's box geoms along x (the sole's length)
  bool any() const { return !model.empty() || torso_mass_scale != 1.0 || friction != 0.0 || foot_length_scale != 1.0; }
};

struct PlantParams {
  double physics_dt = 0.001;   // s
  double servo_integral_time = 0.2;  // s, T_i of the joint servos' integral action (kp / T_i); 0 = none
  double control_dt = 0.002;   // s, a multiple of physics_dt
  double fall_height = 0.45;   // m: base below this height counts as a fall
  unsigned seed = 1;           // sensor noise
  NoiseParams noise;
  ModelMismatch mismatch;

  // Reads the [plant], [plant.noise] and [plant.mismatch] keys; throws io::InputError for a bad value.
  static PlantParams fromConfig(io::Config& c);
  int substeps() const;
};

// One physics step's joint readings (Plant::recordJointSamples): the encoders as the controller would read them
// and the true joint positions and velocities.
struct JointSample {
  double t = 0;
  robot::JointVector encoder = robot::JointVector::Zero(), s = robot::JointVector::Zero(), ds = robot::JointVector::Zero();
};

// The plant's model: `nominal` (the controller's), or a copy changed by p.mismatch (throws io::InputError for a
// model without the bodies or geoms it scales).
robot::MjModelPtr plantModel(const robot::MjModelPtr& nominal, const PlantParams& p);

class Plant {
 public:
  // `model`: the controller's; the physics runs plantModel(model, params) (the same unless params.mismatch).
  Plant(robot::MjModelPtr model, PlantParams params);

  // Joint positions s0, both soles flat on the ground at z = 0, zero velocity; clears pushes and falls.
  void reset(const robot::JointVector& s0);
  // Advances one control period holding the joint references. Each joint's 1 kHz servo (a position-controlled
  // robot's firmware PID) applies kp (s_ref - s) + damping (ds_ref - ds) + (kp / T_i) * integral of (s_ref - s),
  // kp, damping and the torque limit from the model; the integral is clamped to half the torque limit.
  void step(const robot::JointVector& s_ref, const robot::JointVector& ds_ref = robot::JointVector::Zero());
  void addPush(const Push& p);  // throws io::InputError for an unknown body
  size_t pushCount() const { return pushes_.size(); }
  // The world force of the i-th added push, fixed in the heading frame when it started; zero before it started.
  const Eigen::Vector3d& pushForceWorld(size_t i) const { return pushes_.at(i).force_world; }

  // Datasets at the physics rate: while on, step() keeps one JointSample per physics step. The last one's
  // encoders are sensors().s; the intermediate ones draw their noise from a separate generator, so the
  // controller's readings do not depend on recording.
  void recordJointSamples(bool on) { record_ = on; }
  const std::vector<JointSample>& jointSamples() const { return samples_; }  // of the last step()

  const robot::Sensors& sensors() const { return sensors_; }
  const robot::TrueState& truth() const { return truth_; }
  bool fallen() const { return fall_time_ >= 0; }
  double fallTime() const { return fall_time_; }
  double time() const;
  const Eigen::Vector3d& pushForce() const { return push_force_; }  // world, currently applied
  const PlantParams& params() const { return params_; }
  const robot::MjModelPtr& model() const { return model_; }

 private:
  struct ActivePush {
    Push push;
    int body;
    Eigen::Vector3d force_world = Eigen::Vector3d::Zero();
    bool started = false;
  };
  struct FtSensor {
    int force_adr, torque_adr;
    robot::Wrench bias;
  };

  void applyPushes();
  void readSensors();
  void readTruth();
  void detectFall();
  robot::Wrench readFt(FtSensor& ft);
  double gauss(double std) { return std > 0 ? std * normal_(rng_) : 0.0; }
  double encoderReading(int joint, std::mt19937_64& rng, std::normal_distribution<double>& normal);
  void recordSample(bool last);

  robot::MjModelPtr model_;
  PlantParams params_;
  robot::MjDataPtr data_;
  robot::RobotModel kin_;  // base-pose solving, CoM
  std::vector<int> ctrl_of_joint_, ff_of_joint_, enc_adr_;
  robot::JointVector damping_, kp_, tau_max_, integral_;
  std::vector<int> foot_geoms_[2];
  int ground_geom_, root_body_;
  int gyro_adr_, acc_adr_, quat_adr_;
  FtSensor ft_[4];  // l_foot, r_foot, l_arm, r_arm
  std::vector<ActivePush> pushes_;
  Eigen::Vector3d push_force_ = Eigen::Vector3d::Zero();
  double fall_time_ = -1;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  robot::Sensors sensors_;
  robot::TrueState truth_;
  bool record_ = false;
  std::vector<JointSample> samples_;
  std::mt19937_64 sample_rng_;
  std::normal_distribution<double> sample_normal_{0.0, 1.0};
};

}  // namespace stylewalk::sim
