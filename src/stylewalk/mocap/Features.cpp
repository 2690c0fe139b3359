#include "stylewalk/mocap/Features.hpp"

#include <cmath>
#include <stdexcept>

namespace stylewalk::mocap {

namespace {

constexpr int kFirst = (kPastPoints - 1) * kPointStep;           // 50 frames of past
constexpr int kAhead = (kPoints - kPastPoints) * kPointStep + 1;  // future of t+1: 61 frames after t

int offset(int i) { return (i - (kPastPoints - 1)) * kPointStep; }

Eigen::Vector2d groundAxis(const Eigen::Matrix3d& R) { return R.col(0).head<2>(); }

// Central differences (one-sided at the ends).
template <typename T>
std::vector<T> derivative(const std::vector<T>& x, double rate) {
  const int n = static_cast<int>(x.size());
  std::vector<T> d(n);
  for (int k = 0; k < n; ++k) {
    const int a = std::max(k - 1, 0), b = std::min(k + 1, n - 1);
    d[k] = (x[b] - x[a]) * (rate / std::max(b - a, 1));
  }
  return d;
}

// Rotation of world ground vectors into the facing frame of frame t.
Eigen::Matrix2d toFacing(const Eigen::Vector2d& d) {
  Eigen::Matrix2d R;
  R << d.x(), d.y(), -d.y(), d.x();
  return R;
}

void names(std::vector<std::string>& out, const std::string& what, int from, int to) {
  for (int i = from; i < to; ++i) {
    out.push_back(what + "_x_" + std::to_string(i));
    out.push_back(what + "_y_" + std::to_string(i));
  }
}

void jointNames(std::vector<std::string>& out) {
  for (auto n : robot::kJointNames) out.push_back("s_" + std::string(n));
  for (auto n : robot::kJointNames) out.push_back("ds_" + std::string(n));
}

// Points [from, to) of the window of frame t: positions | facing | velocities, into row r from column c.
int putWindow(const GroundTrajectory& g, int t, int from, int to, float* row) {
  const Eigen::Matrix2d R = toFacing(g.facing[t]);
  int c = 0;
  const auto put = [&](const Eigen::Vector2d& v) { row[c++] = float(v.x()), row[c++] = float(v.y()); };
  for (int i = from; i < to; ++i) put(R * (g.position[t + offset(i)] - g.position[t]));
  for (int i = from; i < to; ++i) put(R * g.facing[t + offset(i)]);
  for (int i = from; i < to; ++i) put(R * g.velocity[t + offset(i)]);
  return c;
}

int putJoints(const RobotMotion& m, const GroundTrajectory& g, int t, float* row) {
  for (int j = 0; j < robot::kJoints; ++j) {
    row[j] = float(m.joints[t][j]);
    row[robot::kJoints + j] = float(g.ds[t][j]);
  }
  return 2 * robot::kJoints;
}

}  // namespace

std::vector<std::string> inputNames() {
  std::vector<std::string> n;
  names(n, "base_pos", 0, kPoints);
  names(n, "facing", 0, kPoints);
  names(n, "base_vel", 0, kPoints);
  jointNames(n);
  return n;
}

std::vector<std::string> outputNames() {
  std::vector<std::string> n;
  names(n, "base_pos", kPastPoints, kPoints);
  names(n, "facing", kPastPoints, kPoints);
  names(n, "base_vel", kPastPoints, kPoints);
  jointNames(n);
  for (const char* s : {"base_vx", "base_vy", "base_yaw_rate"}) n.push_back(s);
  return n;
}

GroundTrajectory groundTrajectory(robot::RobotModel& model, const RobotMotion& m) {
  if (std::abs(m.rate - kFeatureRate) > 1e-9) throw std::logic_error("features need a motion at 50 Hz");
  GroundTrajectory g;
  const auto chest = model.frame("chest");
  std::vector<double> yaw;
  for (int k = 0; k < m.size(); ++k) {
    model.setState(m.base_position[k], m.base_orientation[k], m.joints[k]);
    const Eigen::Vector2d d = groundAxis(model.framePose(chest).linear()) +
                              groundAxis(m.base_orientation[k].toRotationMatrix());
    g.position.push_back(m.base_position[k].head<2>());
    g.facing.push_back(d.normalized());
    const double a = std::atan2(d.y(), d.x());
    yaw.push_back(yaw.empty() ? a : yaw.back() + std::remainder(a - yaw.back(), 2 * M_PI));  // unwrapped
  }
  g.velocity = derivative(g.position, m.rate);
  g.yaw_rate = derivative(yaw, m.rate);
  g.ds = derivative(m.joints, m.rate);
  return g;
}

int featureSamples(int frames) { return std::max(0, frames - kFirst - kAhead); }

void appendFeatures(robot::RobotModel& model, const RobotMotion& m, io::FeatureMatrix& X, io::FeatureMatrix& Y) {
  const int n = featureSamples(m.size());
  if (n == 0) return;
  const auto g = groundTrajectory(model, m);
  const int r0 = static_cast<int>(X.rows());
  X.conservativeResize(r0 + n, kInputSize);
  Y.conservativeResize(r0 + n, kOutputSize);
  for (int k = 0; k < n; ++k) {
    const int t = kFirst + k;
    float* x = X.row(r0 + k).data();
    x += putWindow(g, t, 0, kPoints, x);
    putJoints(m, g, t, x);
    float* y = Y.row(r0 + k).data();
    y += putWindow(g, t + 1, kPastPoints, kPoints, y);
    y += putJoints(m, g, t + 1, y);
    const Eigen::Vector2d v = toFacing(g.facing[t + 1]) * g.velocity[t + 1];
    y[0] = float(v.x()), y[1] = float(v.y()), y[2] = float(g.yaw_rate[t + 1]);
  }
}

}  // namespace stylewalk::mocap
