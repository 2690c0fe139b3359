// Scenario benchmark of the joint velocity estimation (prints its figures; not a timed test).
// Run: build/bench/bench_estimation [DATA=record-joints folder] [JOINT=l_knee]
// 1. One Kalman filter step (estimation::JointKalmanFilter::update, steady state and before it) and the 26
//    joints' JointVelocityEstimator::update, as the controller would call them.
// 2. One evaluation of the tuning objective (paper eq. kf_ga_of) per sample: a plain JointKalmanFilter loop (the
//    code before), tuning::objective (the gains shared by the segments) and four in lockstep (tuning::objectives,
//    what the GA uses).
// 3. The GA tuning of one joint with the paper's settings (50 generations, population 120), one thread: wall and
//    CPU time (the machine is shared; the load average is printed).
// With DATA the track is that joint of a record-joints dataset; without, a synthetic 60 s quantised sine.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "stylewalk/estimation/JointKalmanFilter.hpp"
#include "stylewalk/tuning/KalmanTuning.hpp"

namespace sw = stylewalk;
namespace tu = sw::tuning;
using Clock = std::chrono::steady_clock;

namespace {

std::string loadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string one, five, fifteen;
  f >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

double seconds(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

tu::JointTrack syntheticTrack(double duration) {
  tu::JointTrack t;
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, 1e-4);
  for (long k = 0; k < std::lround(duration / t.dt); ++k) {
    const double time = k * t.dt, s = 0.3 * std::sin(2 * M_PI * 0.8 * time);
    t.measured.push_back(3.835e-4 * std::round((s + n(rng)) / 3.835e-4));
    t.true_velocity.push_back(0.3 * 2 * M_PI * 0.8 * std::cos(2 * M_PI * 0.8 * time));
  }
  return t;
}


}  // namespace

int main(int argc, char** argv) {
  tu::JointTrack track;
  std::string what = "synthetic 60 s";
  if (argc > 1) {
    const auto d = tu::readJointDataset(argv[1]);
    const std::string name = argc > 2 ? argv[2] : "l_knee";
    const auto it = std::find(sw::robot::kJointNames.begin(), sw::robot::kJointNames.end(), name);
    if (it == sw::robot::kJointNames.end()) return std::fprintf(stderr, "unknown joint %s\n", name.c_str()), 2;
    track = d.track(static_cast<int>(it - sw::robot::kJointNames.begin()));
    what = std::string(argv[1]) + " " + name;
  } else {
    track = syntheticTrack(60);
  }
  const std::size_t n = track.measured.size();
  std::printf("track: %s, %zu samples, %zu segments; load average %s\n", what.c_str(), n, track.segment_starts.size(),
              loadAverage().c_str());

  // 1. one filter step
  sw::estimation::KalmanParams xi;  // the placeholders; the step cost does not depend on the values
  {
    sw::estimation::JointKalmanFilter kf(xi, track.dt);
    double sink = 0;
    const int transient = 200;  // steps before the steady state (its covariance update included)
    auto t0 = Clock::now();
    kf.reset(track.measured[0]);
    for (int k = 1; k <= transient; ++k) kf.update(track.measured[k % n]);
    const double t_transient = seconds(t0) / transient;
    for (int k = 0; k < 100000 && !kf.steadyState(); ++k) kf.update(track.measured[k % n]);
    t0 = Clock::now();
    for (std::size_t k = 0; k < n; ++k) kf.update(track.measured[k]), sink += kf.velocity();
    const double t_steady = seconds(t0) / n;
    std::printf("JointKalmanFilter::update: %.1f ns (steady state), %.1f ns (first %d steps, covariance update)  (%g)\n",
                1e9 * t_steady, 1e9 * t_transient, transient, sink * 0);
    sw::estimation::JointVelocityEstimator est(sw::estimation::JointKalmanParams{}, track.dt);
    sw::robot::JointVector enc = sw::robot::JointVector::Constant(track.measured[0]);
    est.reset(enc);
    const int ticks = 20000;
    t0 = Clock::now();
    for (int k = 0; k < ticks; ++k) {
      enc.setConstant(track.measured[k % n]);
      est.update(enc);
      sink += est.velocity()[0];
    }
    std::printf("JointVelocityEstimator::update, 26 joints: %.2f us per call  (%g)\n", 1e6 * seconds(t0) / ticks, sink * 0);
  }

  // 2. the objective
  const tu::TuningParams p;
  {
    std::vector<sw::estimation::KalmanParams> four(4, xi);
    for (int i = 0; i < 4; ++i) four[i].q_acc *= std::pow(10.0, i);
    auto t0 = Clock::now();
    double g = 0;
    const int reps = 5;
    for (int r = 0; r < reps; ++r) g += tu::plainObjective(four[r % 4], track, p.objective);
    const double plain = seconds(t0) / reps;
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r) g += tu::objective(four[r % 4], track, p.objective);
    const double one = seconds(t0) / reps;
    t0 = Clock::now();
    for (int r = 0; r < reps; ++r) g += tu::objectives(four, track, p.objective)[0];
    const double batch = seconds(t0) / reps / 4;
    std::printf("objective G per sample: %.2f ns plain filter loop, %.2f ns shared gains (%.1f ms per evaluation), "
                "%.2f ns four in lockstep  (%g)\n", 1e9 * plain / n, 1e9 * one / n, 1e3 * one, 1e9 * batch / n, g * 0);
  }

  // 3. the GA on one joint, the paper's settings, one thread
  {
    const auto t0 = Clock::now();
    const auto r = tu::tuneJoint(track, 0, p, tu::Method::PaperGa);
    std::printf("GA tuning of one joint (%u generations, population %u, 1 thread): %.1f s wall, %.1f s CPU; "
                "G %.6g -> %.6g; velocity RMSE KF %.4g, FD %.4g (%d ms), ratio %.3f\n",
                p.ga.generations, p.population, seconds(t0), r.cpu_seconds, r.history.front(), r.best_g, r.kf_velocity_rmse,
                r.fd_velocity_rmse, r.fd_window_ms, r.kf_velocity_rmse / r.fd_velocity_rmse);
  }
  return 0;
}
