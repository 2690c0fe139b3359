#pragma once
// A MANN with the generation's layout (124 -> 91) and random weights whose outputs are y_mean + y_std * z,
// z = O(1): joints around the initial walking posture, the base walking forward at `speed` and turning at
// `yaw_rate`. Not a walking model: enough to exercise the autoregression's plumbing deterministically.
#include <random>
#include <string>
#include <vector>

#include "stylewalk/generation/Mann.hpp"
#include "stylewalk/generation/MannFeatures.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace stylewalk::test {

struct TestModelOptions {
  double speed = 0.5, yaw_rate = 0.0;  // m/s, rad/s
  float joint_std = 0.05f, base_std = 0.02f;  // spread of the outputs
  int hidden = 32;                     // expert width (the authors: 512)
  unsigned seed = 3;
  std::vector<std::string> styles;     // a style-conditioned model's style_<name> inputs (named layout)
};

inline generation::MannWeights testMannWeights(const TestModelOptions& o = {}) {
  namespace g = generation;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const auto fill = [&](int rows, int cols, float a) {
    Eigen::MatrixXf m(rows, cols);
    for (int i = 0; i < m.size(); ++i) m.data()[i] = a * u(rng);
    return m;
  };
  const int in = g::kInputSize + static_cast<int>(o.styles.size()), out = g::kOutputSize, k = 4, gh = 16, eh = o.hidden;
  const auto layer = [&](int rows, int cols, int per) {
    return g::MannLayer{fill(rows, cols, std::sqrt(6.0f / float(rows / per + cols))), fill(rows, 1, 0.1f).col(0)};
  };
  g::MannWeights w;
  w.experts = k;
  w.gating = {layer(gh, in, 1), layer(gh, gh, 1), layer(k, gh, 1)};
  w.expert = {layer(k * eh, in, k), layer(k * eh, eh, k), layer(k * out, eh, k)};
  w.x_mean = Eigen::VectorXf::Zero(in);
  w.x_std = Eigen::VectorXf::Ones(in);
  w.y_mean = Eigen::VectorXf::Zero(out);
  w.y_std = Eigen::VectorXf::Constant(out, o.base_std);
  for (int i = 0; i < g::kFuturePoints; ++i) {
    const double t = 0.2 * (i + 1);
    w.y_mean[2 * i] = float(o.speed * t);
    w.y_mean[g::kOutFacing + 2 * i] = 1.0f;
    w.y_mean[g::kOutVelocity + 2 * i] = float(o.speed);
  }
  const robot::JointVector s0 = robot::initialPosture();
  for (int j = 0; j < robot::kJoints; ++j) {
    w.y_mean[g::kOutJoints + j] = float(s0[j]);
    w.y_std[g::kOutJoints + j] = o.joint_std;
    w.y_std[g::kOutJoints + robot::kJoints + j] = 10 * o.joint_std;
  }
  w.y_mean[g::kOutBaseVelocity] = float(o.speed);
  w.y_mean[g::kOutBaseVelocity + 2] = float(o.yaw_rate);
  w.y_std[g::kOutBaseVelocity + 2] = o.base_std * 0.1f;
  if (!o.styles.empty()) {  // the names checkMannLayout reads, and the style inputs
    w.input_names.assign(g::kInputSize, "x");
    w.input_names[0] = "base_pos_x_0", w.input_names[g::kInFacing] = "facing_x_0";
    w.input_names[g::kInVelocity] = "base_vel_x_0";
    w.input_names[g::kInJoints] = "s_" + std::string(robot::kJointNames[0]);
    w.input_names[g::kInJoints + robot::kJoints] = "ds_" + std::string(robot::kJointNames[0]);
    for (const auto& s : o.styles) w.input_names.push_back(g::kStyleInput + s);
  }
  return w;
}

// The posture the oscillator swings about: the initial one with both knees bent by 0.3 rad more.
inline robot::JointVector oscillatorCentre() {
  robot::JointVector s = robot::initialPosture();
  s[3] -= 0.3, s[9] -= 0.3;  // l_knee, r_knee (negative = bent)
  return s;
}

// A MANN that is exactly affine (every expert the same; ELU in its linear region behind a bias of 10, taken
// out again by the last layer): y = M x + c. Its joints are harmonic oscillators about oscillatorCentre(),
// s' = s + dt ds, ds' = ds - omega^2 dt (s - s0), so a posture started off s0 swings for ever: the knees out
// of phase lift the feet in turn. The base part of the output is the test model's (walking at `speed`).
inline generation::MannWeights oscillatorMannWeights(double period = 1.0, double speed = 0.5) {
  namespace g = generation;
  const int in = g::kInputSize, out = g::kOutputSize, k = 2, n = robot::kJoints;
  const float bias = 10;
  const double dt = g::kNetworkPeriod, w2 = std::pow(2 * M_PI / period, 2);
  Eigen::MatrixXf M = Eigen::MatrixXf::Zero(out, in);
  Eigen::VectorXf c = Eigen::VectorXf::Zero(out);
  const robot::JointVector s0 = oscillatorCentre();
  for (int j = 0; j < n; ++j) {
    const int s = g::kOutJoints + j, ds = s + n, xs = g::kInJoints + j, xds = xs + n;
    M(s, xs) = 1, M(s, xds) = float(dt);
    M(ds, xs) = float(-w2 * dt), M(ds, xds) = float(1 - w2 * dt * dt), c[ds] = float(w2 * dt * s0[j]);
  }
  for (int i = 0; i < g::kFuturePoints; ++i) {
    c[2 * i] = float(speed * 0.2 * (i + 1));
    c[g::kOutFacing + 2 * i] = 1;
    c[g::kOutVelocity + 2 * i] = float(speed);
  }
  c[g::kOutBaseVelocity] = float(speed);
  const auto stack = [&](const Eigen::MatrixXf& W, const Eigen::VectorXf& b) {
    g::MannLayer l{Eigen::MatrixXf(k * W.rows(), W.cols()), Eigen::VectorXf(k * W.rows())};
    for (int e = 0; e < k; ++e) l.w.middleRows(e * W.rows(), W.rows()) = W, l.b.segment(e * W.rows(), W.rows()) = b;
    return l;
  };
  g::MannWeights w;
  w.experts = k;
  const auto zero = [](int r, int cols) { return g::MannLayer{Eigen::MatrixXf::Zero(r, cols), Eigen::VectorXf::Zero(r)}; };
  w.gating = {zero(4, in), zero(4, 4), zero(k, 4)};
  w.expert = {stack(Eigen::MatrixXf::Identity(in, in), Eigen::VectorXf::Constant(in, bias)),
              stack(Eigen::MatrixXf::Identity(in, in), Eigen::VectorXf::Zero(in)),
              stack(M, c - M * Eigen::VectorXf::Constant(in, bias))};
  w.x_mean = Eigen::VectorXf::Zero(in), w.x_std = Eigen::VectorXf::Ones(in);
  w.y_mean = Eigen::VectorXf::Zero(out), w.y_std = Eigen::VectorXf::Ones(out);
  return w;
}

// The start of oscillatorMannWeights' swing: the knees `amplitude` off its centre, out of phase.
inline robot::JointVector swingingPosture(double amplitude = 0.25) {
  robot::JointVector s = oscillatorCentre();
  s[3] += amplitude, s[9] -= amplitude;  // l_knee, r_knee
  return s;
}

}  // namespace stylewalk::test
