#include "stylewalk/control/QpInverseKinematics.hpp"

#include <algorithm>

namespace stylewalk::control {

using robot::kDofs;
using robot::kJoints;

IkParams IkParams::fromConfig(io::Config& c) {
  IkParams p;
  io::ConfigGroup g = c.group("control.ik");
  p.foot_kp_linear = g.number("foot_kp_linear", p.foot_kp_linear, 0, 1e3);
  p.foot_kp_angular = g.number("foot_kp_angular", p.foot_kp_angular, 0, 1e3);
  p.com_kp = g.number("com_kp", p.com_kp, 0, 1e3);
  p.root_kp = g.number("root_kp", p.root_kp, 0, 1e3);
  p.chest_kp = g.number("chest_kp", p.chest_kp, 0, 1e3);
  p.chest_weight = g.number("chest_weight", p.chest_weight, 0, 1e6);
  p.chest_tilt_weight = g.number("chest_tilt_weight", p.chest_tilt_weight, 0, 1e6);
  p.root_tilt_weight = g.number("root_tilt_weight", p.root_tilt_weight, 0, 1e6);
  p.root_yaw_weight = g.number("root_yaw_weight", p.root_yaw_weight, 0, 1e6);
  p.angular_momentum_weight = g.number("angular_momentum_weight", p.angular_momentum_weight, 0, 1e6);
  p.joint_kp = g.number("joint_kp", p.joint_kp, 0, 1e3);
  p.joint_weight = g.number("joint_weight", p.joint_weight, 1e-6, 1e6);
  p.arm_joint_weight = g.number("arm_joint_weight", p.arm_joint_weight, 1e-6, 1e6);
  p.hip_yaw_joint_weight = g.number("hip_yaw_joint_weight", p.hip_yaw_joint_weight, 0, 1e6);
  p.limit_gain = g.number("limit_gain", p.limit_gain, 0, 1);
  p.max_joint_velocity = g.number("max_joint_velocity", p.max_joint_velocity, 0.01, 100);
  return p;
}

QpInverseKinematics::QpInverseKinematics(robot::MjModelPtr model, IkParams p)
    : p_(p),
      model_(std::move(model)),
      qp_(kDofs, 15, 0),
      soft_qp_(kDofs, 12, 0),
      solver_(kDofs, 15, 0),
      soft_solver_(kDofs, 12, 0) {
  feet_[kLeft] = model_.frame("l_sole");
  feet_[kRight] = model_.frame("r_sole");
  chest_ = model_.frame("chest");
  root_ = model_.frame("root_link");
  joint_weights_.setConstant(p_.joint_weight);
  joint_weights_.tail<8>().setConstant(p_.arm_joint_weight);  // the two arms close the joint order
  if (p_.hip_yaw_joint_weight > 0)
    for (const char* hip : {"l_hip_yaw", "r_hip_yaw"}) joint_weights_[model_.jointIndex(hip)] = p_.hip_yaw_joint_weight;
}

void QpInverseKinematics::reset(const Eigen::Isometry3d& base, const robot::JointVector& s) {
  base_ = base;
  s_ = s;
  nu_.setZero();
  solver_.resetWarmStart();
}

void QpInverseKinematics::addOrientationTask(robot::Frame f, const Eigen::Matrix3d& desired,
                                             const Eigen::Vector3d& weights) {
  model_.frameJacobian(f, J_);
  const Eigen::Vector3d err = p_.chest_kp * math::logSO3(desired * model_.framePose(f).linear().transpose());
  const auto Jw = J_.bottomRows<3>();
  qp_.H.noalias() += Jw.transpose() * weights.asDiagonal() * Jw;
  qp_.g.noalias() -= Jw.transpose() * weights.asDiagonal() * err;
}

void QpInverseKinematics::buildCost(const IkTargets& t) {
  qp_.H.setZero();
  qp_.g.setZero();
  // chest: yaw (world z, the authors' task) and tilt (world x, y) weighted apart; root: tilt and yaw apart
  addOrientationTask(chest_, t.chest, Eigen::Vector3d(p_.chest_tilt_weight, p_.chest_tilt_weight, p_.chest_weight));
  addOrientationTask(root_, t.root, Eigen::Vector3d(p_.root_tilt_weight, p_.root_tilt_weight, p_.root_yaw_weight));
  // centroidal angular momentum: A_ang nu = L_des
  model_.centroidalMomentumMatrix(J_);
  const auto Al = J_.bottomRows<3>();
  qp_.H.noalias() += p_.angular_momentum_weight * Al.transpose() * Al;
  qp_.g.noalias() -= p_.angular_momentum_weight * Al.transpose() * t.angular_momentum;
  // joint regularisation: ds = ds_postural + kp (s_postural - s)
  for (int i = 0; i < kJoints; ++i) {
    qp_.H(6 + i, 6 + i) += joint_weights_[i];
    qp_.g[6 + i] -= joint_weights_[i] * (t.posture_velocity[i] + p_.joint_kp * (t.posture[i] - s_[i]));
  }
  qp_.H.diagonal().head<6>().array() += p_.base_regularisation;
}

void QpInverseKinematics::buildBounds(math::QpProblem& qp, double dt) const {
  const double v = p_.max_joint_velocity;
  for (int i = 0; i < kJoints; ++i) {
    qp.lower[6 + i] = std::max(-v, p_.limit_gain * (model_.jointLower()[i] - s_[i]) / dt);
    qp.upper[6 + i] = std::min(v, p_.limit_gain * (model_.jointUpper()[i] - s_[i]) / dt);
  }
}

void QpInverseKinematics::setBaseTilt(const Eigen::Matrix3d& measured) {
  base_.linear() = math::rotZ(math::yawOf(base_.linear())) * math::rotZ(-math::yawOf(measured)) * measured;
}

math::QpStatus QpInverseKinematics::step(const IkTargets& t, double dt) {
  model_.setState(base_.translation(), Eigen::Quaterniond(base_.linear()), s_);
  buildCost(t);
  buildBounds(qp_, dt);
  // hard tasks: rows 0-11 feet, 12-13 CoM xy, 14 root z
  for (int k = 0; k < 2; ++k) {
    model_.frameJacobian(feet_[k], J_);
    const Eigen::Isometry3d H = model_.framePose(feet_[k]);
    const FootState& f = t.feet[k];
    qp_.A.middleRows<6>(6 * k) = J_;
    qp_.b.segment<3>(6 * k) = f.linear_velocity + p_.foot_kp_linear * (f.pose.translation() - H.translation());
    qp_.b.segment<3>(6 * k + 3) =
        f.angular_velocity + p_.foot_kp_angular * math::logSO3(f.pose.linear() * H.linear().transpose());
  }
  model_.comJacobian(Jcom_);
  qp_.A.middleRows<2>(12) = Jcom_.topRows<2>();
  qp_.b.segment<2>(12) = t.com_vel_xy + p_.com_kp * (t.com_xy - model_.comPosition().head<2>());
  model_.frameJacobian(root_, J_);
  qp_.A.row(14) = J_.row(2);
  qp_.b[14] = t.root_z_vel + p_.root_kp * (t.root_z - model_.framePose(root_).translation().z());

  math::QpStatus status = solver_.solve(qp_);
  if (status == math::QpStatus::Optimal) {
    nu_ = solver_.solution();
  } else {
    // CoM and root become soft tasks; if even that fails, stand still for this tick.
    ++failures_;
    soft_qp_.H = qp_.H;
    soft_qp_.g = qp_.g;
    soft_qp_.A = qp_.A.topRows<12>();
    soft_qp_.b = qp_.b.head<12>();
    const auto Ac = qp_.A.bottomRows<3>();
    soft_qp_.H.noalias() += p_.fallback_weight * Ac.transpose() * Ac;
    soft_qp_.g.noalias() -= p_.fallback_weight * Ac.transpose() * qp_.b.tail<3>();
    soft_qp_.lower = qp_.lower;
    soft_qp_.upper = qp_.upper;
    if (soft_solver_.solve(soft_qp_) == math::QpStatus::Optimal) {
      nu_ = soft_solver_.solution();
      ++fallbacks_;
    } else {
      nu_.setZero();
    }
  }
  // forward Euler; the base orientation is integrated on SO(3) with the world-frame angular velocity
  base_.translation() += dt * nu_.head<3>();
  base_.linear() = math::expSO3(dt * nu_.segment<3>(3)) * base_.linear();
  s_ += dt * nu_.tail<kJoints>();
  s_ = s_.cwiseMax(model_.jointLower()).cwiseMin(model_.jointUpper());
  return status;
}

}  // namespace stylewalk::control
