#pragma once
// The measured external force the NMPC takes as a disturbance on its first knot (paper III-B, "estimated
// external force as a measured disturbance ... non-zero only for the first sample").
// The first knot holds one force for the whole T_MPC, and in rhp mode that force is the only way a push enters
// the integrated state, so what it should carry is the impulse of the push: the mean of the estimate over the
// last T_MPC, not the sample of the solve tick. The momentum observer also reads 20-50 ms peaks of ~0.8 N/kg at
// every lift-off and, once a foot rolls onto its edge, alternating readings of several N/kg (the legged
// odometry's anchor foot is no longer at rest); sampled, one such reading kicks the rhp state by up to 0.3 m/s.
// The mean over the window averages both out; what is left is zeroed below `threshold` and saturated at `max`.
#include <Eigen/Core>

#include "stylewalk/io/Config.hpp"

namespace stylewalk::adjustment {

struct DisturbanceParams {
  double threshold = 0.7;  // N/kg: smaller means count as zero (the reference implementation's threshold)
  double max = 2.0;        // N/kg: larger means are scaled down to this norm (a 68 N push on 56.6 kg is 1.2)
  bool window_mean = true; // false: the estimate of the solve tick, as the reference implementation
  // keys external_force_* of the group its owner gives (the walking stack's: estimation)
  static DisturbanceParams fromConfig(io::ConfigGroup g) {
    DisturbanceParams p;
    p.threshold = g.number("external_force_threshold", p.threshold, 0, 100);
    p.max = g.number("external_force_max", p.max, 0, 1000);
    p.window_mean = g.boolean("external_force_window_mean", p.window_mean);
    return p;
  }
};

// Accumulates the per-tick estimate between two solves; allocates nothing.
class DisturbanceWindow {
 public:
  explicit DisturbanceWindow(DisturbanceParams p = {}) : p_(p) {}
  void add(const Eigen::Vector3d& f) {
    sum_ += f, last_ = f;
    ++n_;
  }
  // The disturbance for the solve now; starts the next window.
  Eigen::Vector3d take() {
    Eigen::Vector3d f = !p_.window_mean ? last_ : n_ > 0 ? Eigen::Vector3d(sum_ / n_) : Eigen::Vector3d::Zero();
    sum_.setZero(), n_ = 0;
    const double norm = f.norm();
    if (norm < p_.threshold) return Eigen::Vector3d::Zero();
    return norm > p_.max ? Eigen::Vector3d(f * (p_.max / norm)) : f;
  }

 private:
  DisturbanceParams p_;
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero(), last_ = Eigen::Vector3d::Zero();
  int n_ = 0;
};

}  // namespace stylewalk::adjustment
