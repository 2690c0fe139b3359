#include "stylewalk/tuning/KalmanObjective.hpp"

#include <cmath>
#include <stdexcept>

namespace stylewalk::tuning {

ObjectiveParams ObjectiveParams::fromConfig(io::Config& c) {
  ObjectiveParams p;
  p.w_jerk = c.number("estimation.tuning.w_jerk", p.w_jerk, 0, 1e6);
  p.w_acc = c.number("estimation.tuning.w_acc", p.w_acc, 0, 1e6);
  p.drift_window_s = c.number("estimation.tuning.drift_window", p.drift_window_s, 0.002, 1e4);
  return p;
}

namespace {

// Calls f(k, filter) for every sample k after its segment's first, the filter updated with sample k.
template <class F>
void runFilter(const estimation::KalmanParams& xi, const JointTrack& t, F&& f) {
  estimation::JointKalmanFilter kf(xi, t.dt);
  const std::size_t n = t.measured.size();
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s], end = s + 1 < t.segment_starts.size() ? t.segment_starts[s + 1] : n;
    kf.reset(t.measured[begin]);
    f(begin, kf, true);
    for (std::size_t k = begin + 1; k < end; ++k) {
      kf.update(t.measured[k]);
      f(k, kf, false);
    }
  }
}

}  // namespace

double objective(const estimation::KalmanParams& xi, const JointTrack& t, const ObjectiveParams& p) {
  const double dt = t.dt;
  const auto window = static_cast<long>(std::lround(p.drift_window_s / dt));
  double sum = 0, prev_acc = 0, s_v = 0, s_a = 0, v_a = 0;
  long since_restart = 0;
  runFilter(xi, t, [&](std::size_t k, const estimation::JointKalmanFilter& kf, bool first) {
    const double s = t.measured[k], acc = kf.acceleration();
    if (first || ++since_restart >= window) {  // the integrals restart from the measurement
      s_v = s_a = s;
      v_a = kf.velocity();
      since_restart = 0;
      if (first) prev_acc = acc;
    } else {
      s_v += dt * kf.velocity();  // ŝ^v: position integrated from the estimated velocity
      v_a += dt * acc;            // ŝ^a: integrated twice from the estimated acceleration
      s_a += dt * v_a;
    }
    const double jerk = (acc - prev_acc) / dt;
    prev_acc = acc;
    const double e = s - kf.position(), ev = s - s_v, ea = s - s_a;
    // paper eq. kf_ga_of: G_i = -(w_j jerk² + w_a acc² + (s - ŝ)² + (s - ŝ^v)² + (s - ŝ^a)²)
    sum -= p.w_jerk * jerk * jerk + p.w_acc * acc * acc + e * e + ev * ev + ea * ea;
  });
  return sum;
}

std::vector<double> kalmanVelocity(const estimation::KalmanParams& xi, const JointTrack& t) {
  std::vector<double> v(t.measured.size());
  runFilter(xi, t, [&](std::size_t k, const estimation::JointKalmanFilter& kf, bool) { v[k] = kf.velocity(); });
  return v;
}

std::vector<double> finiteDifferenceVelocity(const JointTrack& t, int window) {
  std::vector<double> v(t.measured.size(), 0.0);
  const std::size_t n = t.measured.size();
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s], end = s + 1 < t.segment_starts.size() ? t.segment_starts[s + 1] : n;
    for (std::size_t k = begin + 1; k < end; ++k) {
      const std::size_t back = std::min<std::size_t>(window, k - begin);
      v[k] = (t.measured[k] - t.measured[k - back]) / (back * t.dt);
    }
  }
  return v;
}

double velocityRmse(const std::vector<double>& estimate, const JointTrack& t, std::size_t skip) {
  if (t.true_velocity.size() != t.measured.size() || estimate.size() != t.measured.size()) {
    throw std::invalid_argument("velocityRmse: the track has no true velocity of its size");
  }
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s] + skip;
    const std::size_t end = s + 1 < t.segment_starts.size() ? t.segment_starts[s + 1] : t.measured.size();
    for (std::size_t k = begin; k < end; ++k, ++count) sum += std::pow(estimate[k] - t.true_velocity[k], 2);
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

}  // namespace stylewalk::tuning
