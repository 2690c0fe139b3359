#include "stylewalk/robot/RobotModel.hpp"

#include <string>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::robot {

Eigen::Vector2d RobotModel::soleHalfSize() const {
  const mjModel* m = model_.get();
  Eigen::Vector2d size[2];
  const char* names[2] = {"l_foot", "r_foot"};
  for (int f = 0; f < 2; ++f) {
    const int g = mj_name2id(m, mjOBJ_GEOM, names[f]);
    if (g < 0 || m->geom_type[g] != mjGEOM_BOX) {
      throw io::InputError(std::string("model has no box geom '") + names[f] + "' (the sole)");
    }
    size[f] << m->geom_size[3 * g], m->geom_size[3 * g + 1];
  }
  if (size[0] != size[1]) throw io::InputError("model: the geoms 'l_foot' and 'r_foot' differ in size");
  return size[0];
}

RobotModel::RobotModel(MjModelPtr model) : model_(std::move(model)), data_(mj_makeData(model_.get())) {
  const mjModel* m = model_.get();
  if (m->nv != kDofs || m->jnt_type[0] != mjJNT_FREE) {
    throw io::InputError("model must have a free base and " + std::to_string(kJoints) + " hinge joints (nv = " +
                         std::to_string(m->nv) + ")");
  }
  for (int i = 0; i < kJoints; ++i) {
    const std::string name(kJointNames[i]);
    int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (j < 0) throw io::InputError("model has no joint '" + name + "'");
    qpos_adr_.push_back(m->jnt_qposadr[j]);
    dof_adr_.push_back(m->jnt_dofadr[j]);
    lower_[i] = m->jnt_range[2 * j];
    upper_[i] = m->jnt_range[2 * j + 1];
  }
  root_body_ = m->jnt_bodyid[0];
  for (int b = 1; b < m->nbody; ++b) mass_ += m->body_mass[b];
  jacp_.resize(3 * m->nv);
  jacr_.resize(3 * m->nv);
  crb_.resize(10 * m->nbody);
  cmm_.resize(6 * m->nv);
  setState(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), JointVector::Zero());
}

int RobotModel::jointIndex(std::string_view name) const {
  for (int i = 0; i < kJoints; ++i)
    if (kJointNames[i] == name) return i;
  throw io::InputError("unknown joint '" + std::string(name) + "'");
}

void RobotModel::setState(const Eigen::Vector3d& p, const Eigen::Quaterniond& quat, const Vector6d& twist,
                          const JointVector& s, const JointVector& ds) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const Eigen::Quaterniond q = quat.normalized();
  base_rot_ = q.toRotationMatrix();
  Eigen::Map<Eigen::Vector3d>(d->qpos) = p;
  d->qpos[3] = q.w(), d->qpos[4] = q.x(), d->qpos[5] = q.y(), d->qpos[6] = q.z();
  Eigen::Map<Eigen::Vector3d>(d->qvel) = twist.head<3>();
  Eigen::Map<Eigen::Vector3d>(d->qvel + 3) = base_rot_.transpose() * twist.tail<3>();  // MuJoCo: body-local
  for (int i = 0; i < kJoints; ++i) {
    d->qpos[qpos_adr_[i]] = s[i];
    d->qvel[dof_adr_[i]] = ds[i];
  }
  nu_ << twist, ds;
  mj_kinematics(m, d);
  mj_comPos(m, d);
}

void RobotModel::setState(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const JointVector& s) {
  setState(p, q, Vector6d::Zero(), s, JointVector::Zero());
}

Frame RobotModel::frame(std::string_view name) const {
  const std::string n(name);
  if (int id = mj_name2id(model_.get(), mjOBJ_SITE, n.c_str()); id >= 0) return {true, id};
  if (int id = mj_name2id(model_.get(), mjOBJ_BODY, n.c_str()); id >= 0) return {false, id};
  throw io::InputError("model has no site or body '" + n + "'");
}

Eigen::Isometry3d RobotModel::framePose(Frame f) const {
  const mjData* d = data_.get();
  const double* pos = f.is_site ? d->site_xpos + 3 * f.id : d->xpos + 3 * f.id;
  const double* mat = f.is_site ? d->site_xmat + 9 * f.id : d->xmat + 9 * f.id;
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  H.translation() = Eigen::Map<const Eigen::Vector3d>(pos);
  H.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return H;
}

template <typename Out>
void RobotModel::fromMujoco(const double* jac, Out&& out) const {
  const int nv = model_->nv;
  Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> Jm(jac, 3, nv);
  out.template leftCols<3>() = Jm.leftCols<3>();
  out.template middleCols<3>(3) = Jm.middleCols<3>(3) * base_rot_.transpose();
  for (int i = 0; i < kJoints; ++i) out.col(6 + i) = Jm.col(dof_adr_[i]);
}

void RobotModel::frameJacobian(Frame f, Jacobian& J) {
  if (f.is_site) {
    mj_jacSite(model_.get(), data_.get(), jacp_.data(), jacr_.data(), f.id);
  } else {
    mj_jacBody(model_.get(), data_.get(), jacp_.data(), jacr_.data(), f.id);
  }
  fromMujoco(jacp_.data(), J.topRows<3>());
  fromMujoco(jacr_.data(), J.bottomRows<3>());
}

Eigen::Vector3d RobotModel::comPosition() const {
  return Eigen::Map<const Eigen::Vector3d>(data_->subtree_com + 3 * root_body_);
}

namespace {
// Momentum [angular; linear] of a rigid body with spatial inertia `I` (MuJoCo's 10-vector layout:
// rotational inertia about the frame origin xx yy zz xy xz yz, first moment m*c, mass m) moving with
// the spatial velocity `v` = [angular; linear] of the same frame:  L = I w + (m c) x v,  p = m v - (m c) x w.
void spatialMomentum(const double* I, const double* v, double* out) {
  const Eigen::Map<const Eigen::Vector3d> w(v), lin(v + 3), mc(I + 6);
  Eigen::Matrix3d rot;
  rot << I[0], I[3], I[4], I[3], I[1], I[5], I[4], I[5], I[2];
  Eigen::Vector3d::Map(out) = rot * w + mc.cross(lin);
  Eigen::Vector3d::Map(out + 3) = I[9] * lin - mc.cross(w);
}
}  // namespace

void RobotModel::centroidalMomentumMatrix(Jacobian& A) {
  // The com-based frames of mj_comPos are centred at the robot CoM with world axes, so the momentum
  // caused by dof k is crb(body of k) * cdof_k, crb being the composite inertia of the body's subtree.
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  std::copy(d->cinert, d->cinert + 10 * m->nbody, crb_.begin());
  for (int b = m->nbody - 1; b > 0; --b) {
    const int p = m->body_parentid[b];
    if (p > 0)
      for (int k = 0; k < 10; ++k) crb_[10 * p + k] += crb_[10 * b + k];
  }
  double col[6];
  for (int k = 0; k < m->nv; ++k) {
    spatialMomentum(&crb_[10 * m->dof_bodyid[k]], d->cdof + 6 * k, col);
    for (int r = 0; r < 6; ++r) cmm_[r * m->nv + k] = col[r];
  }
  fromMujoco(cmm_.data() + 3 * m->nv, A.topRows<3>());  // linear rows
  fromMujoco(cmm_.data(), A.bottomRows<3>());           // angular rows
}

void RobotModel::comJacobian(ComJacobian& J) {
  mj_jacSubtreeCom(model_.get(), data_.get(), jacp_.data(), root_body_);
  fromMujoco(jacp_.data(), J);
}

Eigen::Vector3d RobotModel::comVelocity() {
  ComJacobian J;
  comJacobian(J);
  return J * nu_;
}

Vector6d RobotModel::centroidalMomentum() {
  Jacobian A;
  centroidalMomentumMatrix(A);
  return A * nu_;
}

}  // namespace stylewalk::robot
