#include "stylewalk/sim/Plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "stylewalk/robot/Posture.hpp"

namespace stylewalk::sim {

using robot::kJointNames;
using robot::kJoints;

PlantParams PlantParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("plant");
  PlantParams p;
  p.physics_dt = g.number("physics_dt", p.physics_dt, 1e-4, 0.01);
  p.control_dt = g.number("control_dt", p.control_dt, 1e-4, 0.1);
  p.fall_height = g.number("fall_height", p.fall_height, 0.0, 1.0);
  p.servo_integral_time = g.number("servo_integral_time", p.servo_integral_time, 0.0, 10.0);
  p.seed = static_cast<unsigned>(g.integer("seed", static_cast<int>(p.seed), 0, 1 << 30));
  NoiseParams& n = p.noise;
  n.encoder_resolution_rad = g.number("noise.encoder_resolution_rad", n.encoder_resolution_rad, 0, 0.1);
  n.encoder_std_rad = g.number("noise.encoder_std_rad", n.encoder_std_rad, 0, 0.1);
  n.ft_force_std_n = g.number("noise.ft_force_std_n", n.ft_force_std_n, 0, 100);
  n.ft_torque_std_nm = g.number("noise.ft_torque_std_nm", n.ft_torque_std_nm, 0, 10);
  n.ft_force_bias_n = g.number("noise.ft_force_bias_n", n.ft_force_bias_n, 0, 100);
  n.ft_torque_bias_nm = g.number("noise.ft_torque_bias_nm", n.ft_torque_bias_nm, 0, 10);
  n.gyro_std_rads = g.number("noise.gyro_std_rads", n.gyro_std_rads, 0, 1);
  n.acc_std_ms2 = g.number("noise.acc_std_ms2", n.acc_std_ms2, 0, 10);
  n.orientation_std_rad = g.number("noise.orientation_std_rad", n.orientation_std_rad, 0, 0.5);
  ModelMismatch& mm = p.mismatch;
  mm.model = g.path("mismatch.model", {});
  mm.torso_mass_scale = g.number("mismatch.torso_mass_scale", mm.torso_mass_scale, 0.2, 5);
  mm.friction = g.number("mismatch.friction", mm.friction, 0, 5);
  mm.foot_length_scale = g.number("mismatch.foot_length_scale", mm.foot_length_scale, 0.5, 1.5);
  p.substeps();  // validates the ratio
  return p;
}

robot::MjModelPtr plantModel(const robot::MjModelPtr& nominal, const PlantParams& p) {
  const ModelMismatch& mm = p.mismatch;
  if (!mm.any()) return nominal;
  const robot::MjModelPtr base = mm.model.empty() ? nominal : robot::loadModel(mm.model);
  mjModel* m = mj_copyModel(nullptr, base.get());
  robot::MjModelPtr out(m, [](const mjModel* x) { mj_deleteModel(const_cast<mjModel*>(x)); });
  auto id = [&](mjtObj type, const char* name) {
    const int i = mj_name2id(m, type, name);
    if (i < 0) throw io::InputError(std::string("plant.mismatch: the plant's model has no '") + name + "'");
    return i;
  };
  for (const char* body : {"torso_1", "torso_2", "chest"}) {
    const int b = id(mjOBJ_BODY, body);
    m->body_mass[b] *= mm.torso_mass_scale;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= mm.torso_mass_scale;
  }
  for (int b = 0; b < m->nbody; ++b) m->body_subtreemass[b] = m->body_mass[b];
  for (int b = m->nbody - 1; b > 0; --b) m->body_subtreemass[m->body_parentid[b]] += m->body_subtreemass[b];
  for (const char* foot : {"l_foot", "r_foot"}) {
    const int g = id(mjOBJ_GEOM, foot);
    m->geom_size[3 * g] *= mm.foot_length_scale;
    const Eigen::Map<const Eigen::Vector3d> half(m->geom_size + 3 * g);
    m->geom_rbound[g] = half.norm();  // the box's bounding sphere, used by the collision broad phase
    if (mm.friction > 0) m->geom_friction[3 * g] = mm.friction;
  }
  if (mm.friction > 0) m->geom_friction[3 * id(mjOBJ_GEOM, "ground")] = mm.friction;  // MuJoCo takes the larger
  robot::MjDataPtr d(mj_makeData(m));
  mj_setConst(m, d.get());  // the constants that depend on the masses (e.g. the constraint solver's weights)
  return out;
}

int PlantParams::substeps() const {
  const double ratio = control_dt / physics_dt;
  const int n = static_cast<int>(std::lround(ratio));
  if (n < 1 || std::abs(ratio - n) > 1e-9) {
    throw io::InputError("plant.control_dt (" + std::to_string(control_dt) +
                         ") must be a whole multiple of plant.physics_dt (" + std::to_string(physics_dt) + ")");
  }
  return n;
}

namespace {
int sensorAdr(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_SENSOR, name.c_str());
  if (id < 0) throw io::InputError("model has no sensor '" + name + "'");
  return m->sensor_adr[id];
}
int bodyId(const mjModel* m, const std::string& name) {
  const int id = mj_name2id(m, mjOBJ_BODY, name.c_str());
  if (id < 0) throw io::InputError("model has no body '" + name + "'");
  return id;
}
}  // namespace

Plant::Plant(robot::MjModelPtr model, PlantParams params)
    : model_(plantModel(model, params)),
      params_(params),
      data_(mj_makeData(model_.get())),
      kin_(model_),
      rng_(params.seed) {
  const mjModel* m = model_.get();
  params_.substeps();
  // The model's own timestep is the physics step; the shared model is not modified.
  if (std::abs(m->opt.timestep - params_.physics_dt) > 1e-12) {
    throw io::InputError("plant.physics_dt (" + std::to_string(params_.physics_dt) +
                         ") differs from the model's timestep (" + std::to_string(m->opt.timestep) + ")");
  }
  for (int i = 0; i < kJoints; ++i) {
    const std::string name(kJointNames[i]);
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (a < 0) throw io::InputError("model has no actuator '" + name + "'");
    ctrl_of_joint_.push_back(a);
    const int ff = mj_name2id(m, mjOBJ_ACTUATOR, (name + "_ff").c_str());
    if (ff < 0) throw io::InputError("model has no actuator '" + name + "_ff'");
    ff_of_joint_.push_back(ff);
    damping_[i] = m->dof_damping[kin_.dofAddress(i)];
    kp_[i] = m->actuator_gainprm[a * mjNGAIN];
    tau_max_[i] = m->actuator_forcerange[2 * a + 1];
    enc_adr_.push_back(sensorAdr(m, "enc_" + name));
  }
  const int feet[2] = {bodyId(m, "l_foot"), bodyId(m, "r_foot")};
  for (int g = 0; g < m->ngeom; ++g)
    for (int k = 0; k < 2; ++k)
      if (m->geom_bodyid[g] == feet[k]) foot_geoms_[k].push_back(g);
  ground_geom_ = mj_name2id(m, mjOBJ_GEOM, "ground");
  if (ground_geom_ < 0) throw io::InputError("model has no geom 'ground'");
  root_body_ = bodyId(m, "root_link");
  gyro_adr_ = sensorAdr(m, "imu_gyro");
  acc_adr_ = sensorAdr(m, "imu_acc");
  quat_adr_ = sensorAdr(m, "imu_quat");
  const char* fts[4] = {"l_foot_ft", "r_foot_ft", "l_arm_ft", "r_arm_ft"};
  for (int k = 0; k < 4; ++k) {
    ft_[k].force_adr = sensorAdr(m, std::string(fts[k]) + "_force");
    ft_[k].torque_adr = sensorAdr(m, std::string(fts[k]) + "_torque");
  }
  reset(robot::initialPosture());
}

double Plant::time() const { return data_->time; }

void Plant::reset(const robot::JointVector& s0) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  const Eigen::Isometry3d H = robot::standingBasePose(kin_, s0);
  const Eigen::Quaterniond q(H.linear());
  Eigen::Map<Eigen::Vector3d>(d->qpos) = H.translation();
  d->qpos[3] = q.w(), d->qpos[4] = q.x(), d->qpos[5] = q.y(), d->qpos[6] = q.z();
  for (int i = 0; i < kJoints; ++i) {
    d->qpos[kin_.qposAddress(i)] = s0[i];
    d->ctrl[ctrl_of_joint_[i]] = s0[i];
    d->ctrl[ff_of_joint_[i]] = 0;
  }
  rng_.seed(params_.seed);
  sample_rng_.seed(params_.seed + 0x9e3779b97f4a7c15ULL);
  sample_normal_.reset();
  for (auto& ft : ft_) {
    for (int a = 0; a < 3; ++a) {
      ft.bias.force[a] = gauss(params_.noise.ft_force_bias_n);
      ft.bias.torque[a] = gauss(params_.noise.ft_torque_bias_nm);
    }
  }
  integral_.setZero();
  pushes_.clear();
  push_force_.setZero();
  fall_time_ = -1;
  // Invariant between control ticks: mj_step1 has run for the current state (see step()).
  mj_forward(m, d);
  readSensors();
  readTruth();
}

void Plant::addPush(const Push& p) {
  checkPushBodies({p}, model_.get());  // the error names where the push came from
  pushes_.push_back({p, bodyId(model_.get(), p.body)});
}

void Plant::applyPushes() {
  mjData* d = data_.get();
  push_force_.setZero();
  for (auto& ap : pushes_) Eigen::Map<robot::Vector6d>(d->xfrc_applied + 6 * ap.body).setZero();
  for (auto& ap : pushes_) {
    const double t = d->time;
    if (t < ap.push.t_s || t >= ap.push.t_s + ap.push.duration_s) continue;
    if (!ap.started) {  // direction in the heading frame at push start
      const Eigen::Matrix3d R = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).toRotationMatrix();
      const double yaw = std::atan2(R(1, 0), R(0, 0)) + ap.push.dir_deg * std::numbers::pi / 180.0;
      ap.force_world = ap.push.force_n * Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
      ap.started = true;
    }
    Eigen::Map<Eigen::Vector3d>(d->xfrc_applied + 6 * ap.body) += ap.force_world;
    push_force_ += ap.force_world;
  }
}

void Plant::step(const robot::JointVector& s_ref, const robot::JointVector& ds_ref) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < kJoints; ++i) d->ctrl[ctrl_of_joint_[i]] = s_ref[i];
  const double ti = params_.servo_integral_time, dt = params_.physics_dt;
  for (int k = 0, n = params_.substeps(); k < n; ++k) {
    for (int i = 0; i < kJoints; ++i) {
      double integral_torque = 0;
      if (ti > 0) {
        const double limit = 0.5 * tau_max_[i] * ti / kp_[i];
        integral_[i] = std::clamp(integral_[i] + dt * (s_ref[i] - d->qpos[kin_.qposAddress(i)]), -limit, limit);
        integral_torque = kp_[i] / ti * integral_[i];
      }
      d->ctrl[ff_of_joint_[i]] = damping_[i] * ds_ref[i] + integral_torque;
    }
    applyPushes();
    // mj_step2 (acceleration, acceleration sensors, integration) + mj_step1 (position and velocity of the new
    // state) = one Euler mj_step, with position/velocity sensors and kinematics of the current state after it.
    mj_step2(m, d);
    mj_step1(m, d);
    if (record_ && k + 1 < n) recordSample(false);
  }
  readSensors();
  readTruth();
  detectFall();
  if (record_) recordSample(true);
}

void Plant::recordSample(bool last) {
  if (samples_.size() >= static_cast<size_t>(params_.substeps())) samples_.clear();
  JointSample& j = samples_.emplace_back();
  j.t = data_->time;
  for (int i = 0; i < kJoints; ++i) {
    j.encoder[i] = last ? sensors_.s[i] : encoderReading(i, sample_rng_, sample_normal_);
    j.s[i] = data_->qpos[kin_.qposAddress(i)];
    j.ds[i] = data_->qvel[kin_.dofAddress(i)];
  }
}

double Plant::encoderReading(int joint, std::mt19937_64& rng, std::normal_distribution<double>& normal) {
  const NoiseParams& n = params_.noise;
  const double q = data_->sensordata[enc_adr_[joint]] + (n.encoder_std_rad > 0 ? n.encoder_std_rad * normal(rng) : 0.0);
  const double res = n.encoder_resolution_rad;
  return res > 0 ? res * std::round(q / res) : q;
}

robot::Wrench Plant::readFt(FtSensor& ft) {
  const double* s = data_->sensordata;
  const NoiseParams& n = params_.noise;
  robot::Wrench w;
  for (int a = 0; a < 3; ++a) {
    // MuJoCo reports the wrench of the proximal body on the distal one; we report its opposite.
    w.force[a] = -s[ft.force_adr + a] + ft.bias.force[a] + gauss(n.ft_force_std_n);
    w.torque[a] = -s[ft.torque_adr + a] + ft.bias.torque[a] + gauss(n.ft_torque_std_nm);
  }
  return w;
}

void Plant::readSensors() {
  const double* s = data_->sensordata;
  const NoiseParams& n = params_.noise;
  sensors_.t = data_->time;
  for (int i = 0; i < kJoints; ++i) sensors_.s[i] = encoderReading(i, rng_, normal_);
  for (int a = 0; a < 3; ++a) {
    sensors_.gyro[a] = s[gyro_adr_ + a] + gauss(n.gyro_std_rads);
    sensors_.acc[a] = s[acc_adr_ + a] + gauss(n.acc_std_ms2);
  }
  const Eigen::Quaterniond q(s[quat_adr_], s[quat_adr_ + 1], s[quat_adr_ + 2], s[quat_adr_ + 3]);
  const Eigen::Vector3d e(gauss(n.orientation_std_rad), gauss(n.orientation_std_rad), gauss(n.orientation_std_rad));
  const double angle = e.norm();
  sensors_.imu_orientation =
      angle > 0 ? (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, e / angle))).normalized() : q;
  sensors_.l_foot = readFt(ft_[0]);
  sensors_.r_foot = readFt(ft_[1]);
  sensors_.l_arm = readFt(ft_[2]);
  sensors_.r_arm = readFt(ft_[3]);
}

void Plant::readTruth() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  robot::TrueState& t = truth_;
  t.t = d->time;
  t.base_pos = Eigen::Map<const Eigen::Vector3d>(d->qpos);
  t.base_quat = Eigen::Quaterniond(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]);
  t.base_twist.head<3>() = Eigen::Map<const Eigen::Vector3d>(d->qvel);
  t.base_twist.tail<3>() = t.base_quat.toRotationMatrix() * Eigen::Map<const Eigen::Vector3d>(d->qvel + 3);
  for (int i = 0; i < kJoints; ++i) {
    t.s[i] = d->qpos[kin_.qposAddress(i)];
    t.ds[i] = d->qvel[kin_.dofAddress(i)];
  }
  t.com = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * root_body_);
  // CoM velocity = total linear momentum / mass: sum over bodies of m_i * (velocity of body CoM).
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double mass = 0;
  for (int b = 1; b < m->nbody; ++b) {
    double vel[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, b, vel, 0);  // at the body's CoM (its inertial frame), world axes
    p += m->body_mass[b] * Eigen::Map<const Eigen::Vector3d>(vel + 3);
    mass += m->body_mass[b];
  }
  t.com_vel = p / mass;
  t.l_contact_force.setZero();
  t.r_contact_force.setZero();
  t.l_contacts = t.r_contacts = 0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == ground_geom_ ? con.geom2 : con.geom2 == ground_geom_ ? con.geom1 : -1;
    if (other < 0) continue;
    for (int k = 0; k < 2; ++k) {
      if (std::find(foot_geoms_[k].begin(), foot_geoms_[k].end(), other) == foot_geoms_[k].end()) continue;
      double f[6], fw[3];
      mj_contactForce(m, d, c, f);
      mju_rotVecMatT(fw, f, con.frame);  // force on geom2 from geom1, world axes
      const Eigen::Vector3d on_foot = (other == con.geom2 ? 1.0 : -1.0) * Eigen::Map<Eigen::Vector3d>(fw);
      (k == 0 ? t.l_contact_force : t.r_contact_force) += on_foot;
      ++(k == 0 ? t.l_contacts : t.r_contacts);
    }
  }
}

void Plant::detectFall() {
  if (fallen()) return;
  const mjData* d = data_.get();
  bool fell = d->qpos[2] < params_.fall_height;
  for (int c = 0; c < d->ncon && !fell; ++c) {
    const mjContact& con = d->contact[c];
    const int other = con.geom1 == ground_geom_ ? con.geom2 : con.geom2 == ground_geom_ ? con.geom1 : -1;
    if (other < 0) continue;
    const bool foot = std::find(foot_geoms_[0].begin(), foot_geoms_[0].end(), other) != foot_geoms_[0].end() ||
                      std::find(foot_geoms_[1].begin(), foot_geoms_[1].end(), other) != foot_geoms_[1].end();
    fell = !foot;
  }
  if (fell) fall_time_ = d->time;
}

}  // namespace stylewalk::sim
