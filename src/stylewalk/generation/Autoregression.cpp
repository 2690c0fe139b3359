#include "stylewalk/generation/Autoregression.hpp"

#include <algorithm>
#include <cmath>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/math/SO3.hpp"


namespace stylewalk::generation {

AutoregressionParams AutoregressionParams::fromConfig(io::Config& c) {
  AutoregressionParams p;
  io::ConfigGroup g = c.group("generation");
  p.foot_corner_x = g.number("foot_corner_x", p.foot_corner_x, 0.01, 0.2);
  p.foot_corner_y = g.number("foot_corner_y", p.foot_corner_y, 0.01, 0.1);
  p.stopped_tolerance = g.number("stopped_tolerance", p.stopped_tolerance, 0, 1);
  p.position_blending = g.number("position_blending", p.position_blending, 0.1, 10);
  p.direction_blending = g.number("direction_blending", p.direction_blending, 0.1, 10);
  p.inference_threads = g.integer("inference_threads", p.inference_threads, 1, Mann::kMaxThreads);
  const std::string yaw = g.string("base_yaw", "predicted");
  if (yaw == "predicted") p.base_yaw = BaseYaw::Predicted;
  else if (yaw == "support_foot") p.base_yaw = BaseYaw::SupportFoot;
  else throw io::InputError(g.full("base_yaw") + ": '" + yaw + "' is neither \"support_foot\" nor \"predicted\"");
  return p;
}

namespace {

void put(Eigen::VectorXf& v, int at, const Eigen::Vector2d& p) {
  v[at] = static_cast<float>(p.x());
  v[at + 1] = static_cast<float>(p.y());
}

Eigen::Vector2d get(const Eigen::VectorXf& v, int at) { return {v[at], v[at + 1]}; }

// Eigen's isApprox (relative) on one block of the input.
bool unchanged(const Eigen::VectorXf& now, const Eigen::Matrix<float, kInputSize, 1>& before, int from, int n, double tol) {
  return now.segment(from, n).isApprox(before.segment(from, n), static_cast<float>(tol));
}

}  // namespace

MannAutoregression::MannAutoregression(MannWeights weights, const robot::MjModelPtr& model,
                                       const AutoregressionParams& p, const std::string& origin)
    : mann_((checkMannLayout(weights, origin), std::move(weights)), p.inference_threads),
      model_(model),
      p_(p),
      chest_(model_.frame("chest")),
      root_(model_.frame("root_link")),
      sole_{model_.frame("l_sole"), model_.frame("r_sole")},
      input_(Eigen::VectorXf::Zero(mann_.weights().inputSize())),
      styles_(mannStyles(mann_.weights())) {
  if (!styles_.empty()) setStyleWeights(styleWeights(styles_.front()));
  const double x = p.foot_corner_x, y = p.foot_corner_y;
  corners_ = {Eigen::Vector3d(x, y, 0), Eigen::Vector3d(x, -y, 0), Eigen::Vector3d(-x, y, 0), Eigen::Vector3d(-x, -y, 0)};
}

Eigen::VectorXf MannAutoregression::styleWeights(const std::string& name) const {
  const auto it = std::find(styles_.begin(), styles_.end(), name);
  if (it == styles_.end() && !(styles_.empty() && name == kDefaultStyle)) {
    std::string known;
    for (const auto& s : styles_.empty() ? std::vector<std::string>{kDefaultStyle} : styles_) known += (known.empty() ? "" : ", ") + s;
    throw io::InputError("style '" + name + "' is not one the model walks (" + known + ")");
  }
  Eigen::VectorXf w = Eigen::VectorXf::Zero(static_cast<long>(styles_.size()));
  if (it != styles_.end()) w[it - styles_.begin()] = 1;
  return w;
}

void MannAutoregression::setStyleWeights(const Eigen::VectorXf& weights) {
  if (weights.size() != static_cast<long>(styles_.size())) throw std::logic_error("style weights of another model");
  input_.tail(weights.size()) = weights;
}

AutoregressiveState MannAutoregression::initialState(const robot::JointVector& s, const Eigen::Isometry3d& base) {
  AutoregressiveState x;
  x.posture.s = s;
  x.posture.base_position = base.translation();
  x.posture.base_orientation = Eigen::Quaterniond(base.linear());
  solveKinematics(x);
  x.past_position.fill(x.posture.base_position.head<2>());
  x.past_facing.fill(x.facing);
  x.past_velocity.fill(Eigen::Vector2d::Zero());
  x.future_position.fill(Eigen::Vector2d::Zero());  // standing: the future is here, facing ahead, at rest
  x.future_facing.fill(Eigen::Vector2d::UnitX());
  x.future_velocity.fill(Eigen::Vector2d::Zero());
  return x;
}

void MannAutoregression::buildInput(const AutoregressiveState& x, const DesiredTrajectory& d) {
  const Eigen::Matrix2d R = toFacingFrame(x.facing);
  const Eigen::Vector2d origin = x.posture.base_position.head<2>();
  for (int i = 0; i < kPastPoints; ++i) {
    const int k = (x.head + i * kPointStep) % kPastSamples;
    put(input_, 2 * i, R * (x.past_position[k] - origin));
    put(input_, kInFacing + 2 * i, R * x.past_facing[k]);
    put(input_, kInVelocity + 2 * i, R * x.past_velocity[k]);
  }
  for (int i = 0; i < kFuturePoints; ++i) {
    const double a = (i + 1.0) / kFuturePoints;
    const double tp = std::pow(a, p_.position_blending), td = std::pow(a, p_.direction_blending);
    const int c = 2 * (kPastPoints + i);
    put(input_, c, (1 - tp) * x.future_position[i] + tp * d.position[i]);
    // normalised: the dataset's facing directions are unit vectors
    put(input_, kInFacing + c, ((1 - td) * x.future_facing[i] + td * d.facing[i]).normalized());
    put(input_, kInVelocity + c, (1 - td) * x.future_velocity[i] + td * d.velocity[i]);
  }
  input_.segment<robot::kJoints>(kInJoints) = x.posture.s.cast<float>();
  input_.segment<robot::kJoints>(kInJoints + robot::kJoints) = x.posture.ds.cast<float>();
}

void MannAutoregression::step(AutoregressiveState& x, const DesiredTrajectory& desired) {
  buildInput(x, desired);
  const double tol = p_.stopped_tolerance;
  x.stopped = x.steps > 0 && unchanged(input_, x.previous_input, 0, kInFacing, tol) &&
              unchanged(input_, x.previous_input, kInFacing, kInFacing, tol) &&
              unchanged(input_, x.previous_input, kInVelocity, kInFacing, tol) &&
              unchanged(input_, x.previous_input, kInJoints, robot::kJoints, tol) &&
              unchanged(input_, x.previous_input, kInJoints + robot::kJoints, robot::kJoints, tol);
  x.previous_input = input_.head<kInputSize>();
  const Eigen::VectorXf& y = mann_.predict(input_);

  for (int i = 0; i < kFuturePoints; ++i) {
    x.future_position[i] = get(y, 2 * i);
    x.future_facing[i] = get(y, kOutFacing + 2 * i);
    x.future_velocity[i] = get(y, kOutVelocity + 2 * i);
  }
  MannPosture& P = x.posture;
  const robot::JointVector s = y.segment<robot::kJoints>(kOutJoints).cast<double>();
  P.s = s.cwiseMax(model_.jointLower()).cwiseMin(model_.jointUpper());
  P.joint_limit_excess = (s - P.s).cwiseAbs().maxCoeff();
  P.ds = y.segment<robot::kJoints>(kOutJoints + robot::kJoints).cast<double>();
  const double yaw_before = math::yawOf(P.base_orientation.toRotationMatrix());
  if (p_.base_yaw == BaseYaw::Predicted) {
    P.yaw_rate = x.stopped ? 0.0 : static_cast<double>(y[kOutBaseVelocity + 2]);
    P.base_orientation =
        Eigen::Quaterniond(Eigen::AngleAxisd(P.yaw_rate * kNetworkPeriod, Eigen::Vector3d::UnitZ()) * P.base_orientation)
            .normalized();
  }
  P.base_velocity.setZero();
  solveKinematics(x, yaw_before);
  pushPast(x);
  ++x.steps;
}

void MannAutoregression::solveKinematics(AutoregressiveState& x, double yaw_before) {
  MannPosture& P = x.posture;
  model_.setState(P.base_position, P.base_orientation, P.s);
  // the support corner: the lowest of the 8
  std::array<Eigen::Vector3d, 2> low;
  std::array<int, 2> low_index{0, 0};
  for (int f = 0; f < 2; ++f) {
    P.sole[f] = model_.framePose(sole_[f]);
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector3d w = P.sole[f] * corners_[c];
      if (c == 0 || w.z() < low[f].z()) low[f] = w, low_index[f] = c;
    }
  }
  const int foot = low[0].z() <= low[1].z() ? 0 : 1;
  const bool new_foot = foot != x.support_foot;
  if (new_foot || low_index[foot] != x.support_corner) {  // a new support: it stays where it is
    x.support_foot = foot;
    x.support_corner = low_index[foot];
    x.anchor = low[foot].head<2>();
  }
  if (new_foot) x.anchor_yaw = math::yawOf(P.sole[foot].linear());
  if (p_.base_yaw == BaseYaw::SupportFoot) {  // turn the robot about its support corner until the sole has its yaw
    const double turn = math::wrapAngle(x.anchor_yaw - math::yawOf(P.sole[foot].linear()));
    if (std::abs(turn) > 0) {
      const Eigen::Matrix3d Rz = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      const Eigen::Vector3d pivot = low[foot];
      P.base_orientation = Eigen::Quaterniond(Rz * P.base_orientation.toRotationMatrix()).normalized();
      P.base_position = pivot + Rz * (P.base_position - pivot);
      model_.setState(P.base_position, P.base_orientation, P.s);
      for (int f = 0; f < 2; ++f) {  // a turn about the vertical keeps which corner is the lowest
        P.sole[f] = model_.framePose(sole_[f]);
        low[f] = P.sole[f] * corners_[low_index[f]];
      }
    }
  }
  // translate the robot so that the support corner is at the anchor, on the ground
  const Eigen::Vector3d shift(x.anchor.x() - low[foot].x(), x.anchor.y() - low[foot].y(), -low[foot].z());
  P.base_position += shift;
  for (int f = 0; f < 2; ++f) {
    P.sole[f].translation() += shift;
    P.lowest_corner[f] = low[f].z() + shift.z();
  }
  x.facing = facingDirection(model_.framePose(chest_).linear(), model_.framePose(root_).linear());
  if (p_.base_yaw == BaseYaw::SupportFoot && std::isfinite(yaw_before)) {  // the turn the hold gave the base
    P.yaw_rate = math::wrapAngle(math::yawOf(P.base_orientation.toRotationMatrix()) - yaw_before) / kNetworkPeriod;
  }

  // base velocity with the support corner at rest: v_c = v_B + J_w w_B + J_s ds = 0 (mixed velocity)
  const Eigen::Vector3d w_B(0, 0, P.yaw_rate);
  model_.frameJacobian(sole_[foot], J_);
  const Eigen::Vector3d r = P.sole[foot].linear() * corners_[x.support_corner];  // corner - sole origin
  Eigen::Matrix3d rx;
  rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  const Eigen::Matrix<double, 3, robot::kDofs> Jc = J_.topRows<3>() - rx * J_.bottomRows<3>();
  robot::DofVector nu;
  nu << Eigen::Vector3d::Zero(), w_B, P.ds;
  P.base_velocity = -(Jc * nu);
  nu.head<3>() = P.base_velocity;
  // C1: CoM and centroidal momentum of the predicted posture (invariant under the translation above)
  model_.centroidalMomentumMatrix(A_);
  const robot::Vector6d h = A_ * nu;
  const double m = model_.totalMass();
  P.com = model_.comPosition() + shift;
  P.com_velocity = h.head<3>() / m;
  P.angular_momentum = h.tail<3>() / m;
}

void MannAutoregression::pushPast(AutoregressiveState& x) const {
  x.past_position[x.head] = x.posture.base_position.head<2>();
  x.past_facing[x.head] = x.facing;
  x.past_velocity[x.head] = x.posture.base_velocity.head<2>();
  x.head = (x.head + 1) % kPastSamples;
}

}  // namespace stylewalk::generation
