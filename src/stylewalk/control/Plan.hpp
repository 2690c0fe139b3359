#pragma once
// What the trajectory control layer consumes: a contact plan per foot and centroidal references.
// Filled by the model-based planner (generation::SimplePlanner) and adjusted by the NMPC.
#include <vector>

#include <Eigen/Geometry>

#include "stylewalk/math/SO3.hpp"
#include "stylewalk/robot/Joints.hpp"

namespace stylewalk::control {

enum Foot { kLeft = 0, kRight = 1 };

// A foot on flat ground from t_on to t_off (t_off = +inf for the last one).
struct Footstep {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // sole origin, world
  double yaw = 0;                                       // sole heading, rad
  double t_on = 0, t_off = 0;
  Eigen::Isometry3d pose() const {
    Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
    H.linear() = math::rotZ(yaw);
    H.translation() = position;
    return H;
  }
};

struct ContactSequence {
  std::vector<Footstep> steps;  // in time order, non-overlapping
  // Index of the step in contact at t, or -1 while swinging.
  int activeAt(double t) const;
  // Index of the next step that starts after t (the landing of the current swing), or -1.
  int nextAfter(double t) const;
  // Index of the latest step that started at or before t (in contact, or the one the foot last left), or -1.
  int lastStartedBy(double t) const;
};

// Centroidal references sampled every dt from t0; linear interpolation in between.
struct CentroidalSample {
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d ang_mom = Eigen::Vector3d::Zero();  // angular momentum about the CoM per unit mass, m^2/s
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();
};

struct CentroidalReference {
  double t0 = 0, dt = 0.01;
  std::vector<CentroidalSample> samples;
  CentroidalSample at(double t) const;
  double endTime() const { return t0 + dt * static_cast<double>(samples.size() - 1); }
};

// Nominal joints sampled every dt from t0 (the network's posture); linear interpolation in between.
struct PostureReference {
  double t0 = 0, dt = 0.01;
  std::vector<robot::JointVector> samples;
  robot::JointVector at(double t) const;
  robot::JointVector velocity(double t) const;  // rad/s, of the segment holding t (zero outside the samples)
};

struct Plan {
  ContactSequence feet[2];
  CentroidalReference centroidal;
  robot::JointVector posture = robot::JointVector::Zero();  // nominal joints (IK postural) where `postures` is empty
  PostureReference postures;                                 // nominal joints over time (generated plans)
  robot::JointVector postureAt(double t) const { return postures.samples.empty() ? posture : postures.at(t); }
};

}  // namespace stylewalk::control
