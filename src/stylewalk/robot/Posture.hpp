#pragma once
#include <Eigen/Geometry>

#include "stylewalk/robot/RobotModel.hpp"

namespace stylewalk::robot {

// The authors' initial walking posture (reference-implementation.md), paper joint order, rad, with one
// correction: r_ankle_roll is -0.035 instead of 0.035. As given, the right sole is rolled 4.1 deg against
// the left one; with the sign flipped the soles are coplanar to 0.09 deg (../shared/robot/README.md), which
// points to a sign convention difference in the source.
JointVector initialPosture();

// Base pose that puts both soles flat (mean sole normal = +z), the mid-point of the soles at the world
// origin (z = 0) and the mean sole heading along +x, for joint positions s.
Eigen::Isometry3d standingBasePose(RobotModel& model, const JointVector& s);

}  // namespace stylewalk::robot
