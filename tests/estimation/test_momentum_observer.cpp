#include <gtest/gtest.h>

#include "stylewalk/estimation/MomentumObserver.hpp"

namespace est = stylewalk::estimation;

namespace {
// A point mass on springy feet: the feet push with k (x0 - x) - d v plus weight, an external force acts
// from t = 1 s to 1.2 s. Returns the observer's estimate at `t_end`, and its largest value from 0.3 s (after
// the start-up of the finite differences) to the push.
struct Observed {
  Eigen::Vector3d at_end, largest_before;
};
Observed simulate(double t_end, const Eigen::Vector3d& f_ext, int window, double tau) {
  const double m = 56.0, dt = 0.002, k = 2000, d = 50;
  est::MomentumObserver obs(0.05, window, tau);
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), v(0.2, -0.1, 0.05), v_filtered = v;  // oscillating from the start
  std::vector<Eigen::Vector3d> history;
  Observed r{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  for (double t = 0; t < t_end; t += dt) {
    const Eigen::Vector3d feet = -k * x - d * v + Eigen::Vector3d(0, 0, m * 9.81);
    const Eigen::Vector3d ext = (t >= 1.0 && t < 1.2) ? f_ext : Eigen::Vector3d::Zero();
    // the velocity the observer gets is windowed and low-passed, like the odometry's
    history.push_back(x);
    const int n = static_cast<int>(history.size());
    if (n > window) v_filtered += dt / (tau + dt) * ((x - history[n - 1 - window]) / (window * dt) - v_filtered);
    const Eigen::Vector3d est = obs.step(v_filtered, feet, m, dt);
    if (t >= 0.3 && t < 1.0) r.largest_before = r.largest_before.cwiseMax(est.cwiseAbs());
    r.at_end = est;
    v += dt * ((feet + ext) / m + Eigen::Vector3d(0, 0, -9.81));
    x += dt * v;
  }
  return r;
}
}  // namespace

TEST(MomentumObserver, SeesAPushAndNothingElse) {
  const Eigen::Vector3d push(0, 68.0, 0);
  const Observed during = simulate(1.19, push, 10, 0.02);
  EXPECT_NEAR(during.at_end.y(), push.y() / 56.0, 0.15 * push.y() / 56.0);  // 5 time constants after onset
  EXPECT_NEAR(during.at_end.x(), 0.0, 0.02);
  // the robot's own motion (springy feet oscillating after a start) is not a push
  EXPECT_LT(during.largest_before.maxCoeff(), 0.02);
  const Observed after = simulate(1.6, push, 10, 0.02);
  EXPECT_LT(after.at_end.norm(), 0.05);
}

TEST(MomentumObserver, RejectsBadParameters) {
  EXPECT_THROW(est::MomentumObserver(0.0, 10, 0.02), std::invalid_argument);
  EXPECT_THROW(est::MomentumObserver(0.05, 0, 0.02), std::invalid_argument);
}
