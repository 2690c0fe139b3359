#include "stylewalk/mocap/Retargeter.hpp"

#include <algorithm>
#include <cmath>

#include "stylewalk/io/Progress.hpp"
#include "stylewalk/math/SO3.hpp"

namespace stylewalk::mocap {

namespace {

constexpr int kUnknowns = robot::kJoints;

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

}  // namespace

std::vector<LinkTargets> resample(const std::vector<LinkTargets>& t, double source_rate, double rate) {
  std::vector<LinkTargets> r;
  if (t.empty()) return r;
  const int last = static_cast<int>(t.size()) - 1;
  const int n = static_cast<int>(std::floor(last / source_rate * rate + 1e-9)) + 1;
  for (int k = 0; k < n; ++k) {
    const double x = k / rate * source_rate;  // position in source frames
    const int i = std::min(static_cast<int>(std::floor(x)), last), j = std::min(i + 1, last);
    LinkTargets u = t[i];
    for (int l = 0; l < kLinks; ++l)
      u.R[l] = Eigen::Quaterniond(t[i].R[l]).slerp(x - i, Eigen::Quaterniond(t[j].R[l])).toRotationMatrix();
    r.push_back(u);
  }
  return r;
}

RetargetParams RetargetParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("mocap.retarget");
  RetargetParams p;
  p.shoulder_roll_min = g.number("shoulder_roll_min", p.shoulder_roll_min, -0.3, 1.5);
  p.max_iterations = g.integer("max_iterations", p.max_iterations, 1, 100);
  p.tolerance = g.number("tolerance", p.tolerance, 1e-9, 0.1);
  p.damping = g.number("damping", p.damping, 1e-9, 10.0);
  p.foot_length = g.number("foot_length", p.foot_length, 0, 0.5);
  p.foot_width = g.number("foot_width", p.foot_width, 0, 0.3);
  p.lift_height = g.number("lift_height", p.lift_height, 0.001, 0.2);
  p.stance_yaw_weight = g.number("stance_yaw_weight", p.stance_yaw_weight, 0.0, 1e4);
  return p;
}

Retargeter::Retargeter(robot::MjModelPtr model, const RetargetParams& p)
    : p_(p), model_(std::move(model)), qp_(kUnknowns, 0, 0), solver_(kUnknowns, 0, 0) {
  for (int i = 0; i < kLinks; ++i) frames_[i] = model_.frame(kLinkNames[i]);
  soles_ = {model_.frame("l_sole"), model_.frame("r_sole")};
  if (p_.foot_length <= 0) p_.foot_length = 2 * model_.soleHalfSize().x();
  if (p_.foot_width <= 0) p_.foot_width = 2 * model_.soleHalfSize().y();
  model_.setState(kZero, Eigen::Quaterniond::Identity(), robot::JointVector::Zero());
  for (int i = 0; i < kLinks; ++i) rest_[i] = model_.framePose(frames_[i]).linear();
  lower_ = model_.jointLower();
  upper_ = model_.jointUpper();
  for (const char* roll : {"l_shoulder_roll", "r_shoulder_roll"}) {
    const int j = model_.jointIndex(roll);
    lower_[j] = std::max(lower_[j], p_.shoulder_roll_min);
  }
}

LinkTargets Retargeter::targets(const SkeletonMap& map, const BvhSkeleton& skeleton, const SkeletonPose& pose) const {
  LinkTargets t;
  const auto F = anatomicalFrames(map, skeleton, pose);
  for (int i = 0; i < kLinks; ++i) {
    t.R[i] = F[i] * rest_[i];
    t.weight[i] = map.segments[i].weight;
  }
  return t;
}

// Gauss-Newton on sum_i w_i |log(R_i* R_i')|^2 (world-frame orientation errors) over the joints, each step a
// bounded QP (math::QpSolver).
robot::JointVector Retargeter::solveJoints(const LinkTargets& t, const robot::JointVector& s0) {
  robot::JointVector s = s0.cwiseMax(lower_).cwiseMin(upper_);
  const Eigen::Quaterniond q(t.R[0]);
  for (int it = 0; it < p_.max_iterations; ++it) {
    model_.setState(kZero, q, s);
    qp_.H.setIdentity();
    qp_.H *= p_.damping;
    qp_.g.setZero();
    for (int i = 1; i < kLinks; ++i) {
      const Eigen::Vector3d e = math::logSO3(t.R[i] * model_.framePose(frames_[i]).linear().transpose());
      model_.frameJacobian(frames_[i], J_);
      const auto Jw = J_.block<3, kUnknowns>(3, 6);
      qp_.H.noalias() += t.weight[i] * Jw.transpose() * Jw;
      qp_.g.noalias() -= t.weight[i] * Jw.transpose() * e;
    }
    qp_.lower = lower_ - s;
    qp_.upper = upper_ - s;
    if (solver_.solve(qp_) != math::QpStatus::Optimal) break;
    s = (s + solver_.solution()).cwiseMax(lower_).cwiseMin(upper_);
    if (solver_.solution().lpNorm<Eigen::Infinity>() < p_.tolerance) break;
  }
  return s;
}

void Retargeter::holdStanceYaw(LinkTargets& t, int foot, double yaw) const {
  const int link = foot == 0 ? kLeftFoot : kRightFoot;
  t.R[link] = math::rotZ(yaw - math::yawOf(t.R[link])) * t.R[link];
  t.weight[link] *= p_.stance_yaw_weight;
}

std::array<Eigen::Vector3d, 8> Retargeter::soleCorners(const Eigen::Quaterniond& base, const robot::JointVector& s) {
  model_.setState(kZero, base, s);
  std::array<Eigen::Vector3d, 8> c;
  const double hx = 0.5 * p_.foot_length, hy = 0.5 * p_.foot_width;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Isometry3d H = model_.framePose(soles_[f]);
    for (int k = 0; k < 4; ++k) c[4 * f + k] = H * Eigen::Vector3d((k & 1) ? hx : -hx, (k & 2) ? hy : -hy, 0.0);
  }
  return c;
}

int Retargeter::Support::update(const std::array<Eigen::Vector3d, 8>& c, const Eigen::Vector3d& base,
                                double lift_height) {
  std::array<int, 2> low;
  for (int f = 0; f < 2; ++f)
    low[f] = static_cast<int>(std::min_element(c.begin() + 4 * f, c.begin() + 4 * f + 4,
                                               [](const auto& a, const auto& b) { return a.z() < b.z(); }) -
                              c.begin());
  if (contact < 0) return contact = c[low[0]].z() <= c[low[1]].z() ? low[0] : low[1];
  const int support = contact / 4, other = 1 - support;
  const double other_height = base.z() + c[low[other]].z();
  if (other_height > lift_height) swinging[other] = true;
  // The swing foot lands, or the other foot sinks lift_height into the ground without a swing (shuffling).
  if ((swinging[other] && other_height <= 0.0) || other_height < -lift_height) {
    swinging[other] = false;
    return contact = low[other];
  }
  return contact = low[support];
}

// Paper III-A: the lowest foot vertex is the fixed contact point. While it stays the contact, the base moves so
// that it keeps its world position; when another vertex becomes the contact (Support::update), that vertex's
// world position with the old contact kept, lowered onto the ground, becomes the new contact point.
RobotMotion Retargeter::retarget(const std::vector<LinkTargets>& frames, double rate, const Eigen::Vector2d& start_xy,
                                 std::ostream* progress) {
  io::ProgressBar bar(progress, "retarget", static_cast<int>(frames.size()));
  RobotMotion m;
  m.rate = rate;
  robot::JointVector s = robot::JointVector::Zero();
  Eigen::Vector3d base(start_xy.x(), start_xy.y(), 0.0), anchor = kZero;
  Support support;
  double stance_yaw = 0;
  for (LinkTargets t : frames) {
    if (support.contact >= 0 && p_.stance_yaw_weight > 0) holdStanceYaw(t, support.contact / 4, stance_yaw);
    s = solveJoints(t, s);
    const Eigen::Quaterniond q(t.R[0]);
    const auto c = soleCorners(q, s);
    const int contact = support.contact;
    const Eigen::Vector3d held = contact < 0 ? base : Eigen::Vector3d(anchor - c[contact]);  // base, contact kept
    if (support.update(c, held, p_.lift_height) != contact) {
      anchor = held + c[support.contact];
      anchor.z() = 0.0;
      if (contact < 0 || support.contact / 4 != contact / 4)
        stance_yaw = math::yawOf(model_.framePose(frames_[support.contact / 4 == 0 ? kLeftFoot : kRightFoot]).linear());
    }
    base = anchor - c[support.contact];
    m.base_position.push_back(base);
    m.base_orientation.push_back(q);
    m.joints.push_back(s);
    m.contact.push_back(support.contact);
    bar.update(m.size(), "frames at 50 Hz");
  }
  return m;
}

}  // namespace stylewalk::mocap
