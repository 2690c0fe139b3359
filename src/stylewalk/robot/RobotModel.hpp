#pragma once
// Controller-side kinematics of the floating-base robot, computed by MuJoCo on a private mjData.
//
// Conventions (used everywhere in the project):
//  * World frame I: z up, gravity -z. Base = root_link; its pose is world_H_base (position, unit quaternion).
//  * Generalised velocity nu (32) = [v_B (3): velocity of the base origin in I; w_B (3): base angular velocity
//    in I; ds (26): joint velocities in the paper's joint order (robot/Joints.hpp)] ("mixed" representation).
//  * A frame Jacobian J (6x32) gives [velocity of the frame origin in I; angular velocity in I] = J nu.
//  * Centroidal momentum h (6) = [linear momentum m v_CoM; angular momentum about the CoM], both in
//    world-aligned axes, h = A(q) nu with A the centroidal momentum matrix (6x32). J_CoM = A.topRows(3) / m.
// No call allocates after construction.
#include <string_view>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "stylewalk/robot/Joints.hpp"
#include "stylewalk/robot/MujocoModel.hpp"

namespace stylewalk::robot {

using DofVector = Eigen::Matrix<double, kDofs, 1>;
using Jacobian = Eigen::Matrix<double, 6, kDofs>;
using ComJacobian = Eigen::Matrix<double, 3, kDofs>;

// A named site or body of the model.
struct Frame {
  bool is_site = true;
  int id = -1;
};

class RobotModel {
 public:
  explicit RobotModel(MjModelPtr model);

  // Joint map: index in the paper's order of a joint name; throws io::InputError for an unknown name.
  int jointIndex(std::string_view name) const;
  const JointVector& jointLower() const { return lower_; }
  const JointVector& jointUpper() const { return upper_; }
  double totalMass() const { return mass_; }
  // Half length (x) and half width (y) of the sole: the foot's box geom ("l_foot", "r_foot", the same size),
  // centred on the sole frame. Throws io::InputError for a model without them.
  Eigen::Vector2d soleHalfSize() const;

  // Sets the state and runs forward kinematics; all getters below refer to the last state set.
  void setState(const Eigen::Vector3d& base_pos, const Eigen::Quaterniond& base_quat, const Vector6d& base_twist,
                const JointVector& s, const JointVector& ds);
  void setState(const Eigen::Vector3d& base_pos, const Eigen::Quaterniond& base_quat, const JointVector& s);

  // Any site or body by name ("l_sole", "r_sole", "chest", "root_link", ...); throws for an unknown name.
  Frame frame(std::string_view name) const;
  Eigen::Isometry3d framePose(Frame f) const;
  void frameJacobian(Frame f, Jacobian& J);

  Eigen::Vector3d comPosition() const;
  void comJacobian(ComJacobian& J);
  Eigen::Vector3d comVelocity();
  void centroidalMomentumMatrix(Jacobian& A);
  Vector6d centroidalMomentum();

  const mjModel& mj() const { return *model_; }
  const MjModelPtr& mjPtr() const { return model_; }
  int qposAddress(int joint) const { return qpos_adr_[joint]; }
  int dofAddress(int joint) const { return dof_adr_[joint]; }
  const DofVector& velocity() const { return nu_; }

 private:
  // Maps a 3 x nv MuJoCo Jacobian (qvel coordinates) into rows of a 6 x 32 one in our convention.
  template <typename Out>
  void fromMujoco(const double* jac_rowmajor, Out&& out) const;

  MjModelPtr model_;
  MjDataPtr data_;
  std::vector<int> qpos_adr_, dof_adr_;  // per paper joint
  JointVector lower_, upper_;
  double mass_ = 0;
  int root_body_ = 1;
  DofVector nu_ = DofVector::Zero();
  Eigen::Matrix3d base_rot_ = Eigen::Matrix3d::Identity();
  std::vector<double> jacp_, jacr_, crb_;   // scratch, sized once
  std::vector<double> cmm_;                 // 6 x nv, MuJoCo spatial order [angular; linear]
};

}  // namespace stylewalk::robot
