#pragma once
// The KF tuning objective of the paper (eq. kf_ga_of) on one joint's recorded encoder positions, and the
// velocity error measures the tuning reports. No pagmo here.
#include <cstddef>
#include <vector>

#include "stylewalk/estimation/JointKalmanFilter.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::tuning {

// Weights of the paper's objective; the paper gives no values (docs/design/estimation.md explains these).
struct ObjectiveParams {
  double w_jerk = 1e-12;         // s⁶: weight of the squared estimated jerk (rad/s³)²
  double w_acc = 1e-10;          // s⁴: weight of the squared estimated acceleration (rad/s²)²
  double drift_window_s = 0.1;   // s: the integrated positions restart from the measured one this often
  static ObjectiveParams fromConfig(io::Config& c);  // [estimation.tuning]
};

// One joint's recording at a fixed rate: encoder readings (and, for evaluation only, the true velocities),
// in continuous segments (the filter restarts at each segment start).
struct JointTrack {
  double dt = 0.001;  // s
  std::vector<double> measured, true_velocity;  // rad, rad/s (true_velocity may be empty)
  std::vector<std::size_t> segment_starts = {0};
};

// 𝒢(ξ) = Σ_i 𝒢_i(ξ) over every sample. The gain sequence (data-independent) is computed once per ξ and shared by
// the segments; the estimates are JointKalmanFilter's (tests/tuning checks it against a plain filter loop).
double objective(const estimation::KalmanParams& xi, const JointTrack& track, const ObjectiveParams& p);
// 𝒢 of several ξ, four at a time in lockstep (the GA's batch evaluation); equal to objective() of each.
std::vector<double> objectives(const std::vector<estimation::KalmanParams>& xi, const JointTrack& track,
                               const ObjectiveParams& p);
// 𝒢 written plainly: one JointKalmanFilter::update per sample, covariances updated in every segment. The reference
// the two above are tested against, and the benchmark's "before".
double plainObjective(const estimation::KalmanParams& xi, const JointTrack& track, const ObjectiveParams& p);

// Velocity estimates over the whole track: the filter's, and the windowed finite difference (y_k - y_{k-n}) / (n dt).
std::vector<double> kalmanVelocity(const estimation::KalmanParams& xi, const JointTrack& track);
std::vector<double> finiteDifferenceVelocity(const JointTrack& track, int window_samples);
// RMS of (estimate - true velocity), leaving out the first `skip` samples of each segment (start-up).
double velocityRmse(const std::vector<double>& estimate, const JointTrack& track, std::size_t skip);

}  // namespace stylewalk::tuning
