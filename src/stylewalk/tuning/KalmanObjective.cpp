#include "stylewalk/tuning/KalmanObjective.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace stylewalk::tuning {

ObjectiveParams ObjectiveParams::fromConfig(io::Config& c) {
  io::ConfigGroup g = c.group("estimation.tuning");
  ObjectiveParams p;
  p.w_jerk = g.number("w_jerk", p.w_jerk, 0, 1e6);
  p.w_acc = g.number("w_acc", p.w_acc, 0, 1e6);
  p.drift_window_s = g.number("drift_window", p.drift_window_s, 0.002, 1e4);
  return p;
}

namespace {

// One past the last sample of segment s.
std::size_t segmentEnd(const JointTrack& t, std::size_t s) {
  return s + 1 < t.segment_starts.size() ? t.segment_starts[s + 1] : t.measured.size();
}

// Calls f(k, filter, first) for every sample k, the filter reset at its segment's first and updated with the others.
template <class F>
void runFilter(const estimation::KalmanParams& xi, const JointTrack& t, F&& f) {
  estimation::JointKalmanFilter kf(xi, t.dt);
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s], end = segmentEnd(t, s);
    kf.reset(t.measured[begin]);
    f(begin, kf, true);
    for (std::size_t k = begin + 1; k < end; ++k) {
      kf.update(t.measured[k]);
      f(k, kf, false);
    }
  }
}

}  // namespace

namespace {

// The gains of one segment's updates. P, and with it the gain, does not depend on the measurements, and every
// segment starts from the same P0, so the gain sequence is computed once per ξ: k[i] is the gain of a segment's
// (i+1)-th update; from the last entry on (the filter's steady state) it is constant. Same arithmetic as
// JointKalmanFilter::update, which is what the estimates are checked against.
std::vector<Eigen::Vector3d> gainSchedule(const estimation::KalmanParams& xi, double dt, std::size_t max_updates) {
  estimation::JointKalmanFilter kf(xi, dt);
  kf.reset(0);
  std::vector<Eigen::Vector3d> k;
  for (std::size_t i = 0; i < max_updates; ++i) {
    kf.update(0);
    k.push_back(kf.gain());
    if (kf.steadyState()) break;
  }
  if (k.empty()) k.push_back(Eigen::Vector3d::Zero());
  return k;
}

// 𝒢 of kLanes parameter sets at once, in lockstep over the samples: the filter recursion of one ξ is a chain of
// dependent operations, several independent ones fill the pipeline (and vectorise in the steady phase).
template <int kLanes>
void objectiveLanes(const estimation::KalmanParams* xi, const JointTrack& t, const ObjectiveParams& p, double* out) {
  const double dt = t.dt;
  const auto window = static_cast<long>(std::lround(p.drift_window_s / dt));
  std::size_t longest = 0;
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t end = segmentEnd(t, s);
    longest = std::max(longest, end - t.segment_starts[s]);
  }
  std::array<std::vector<Eigen::Vector3d>, kLanes> gains;
  std::size_t transient = 0;  // updates until every lane is in its steady state
  for (int l = 0; l < kLanes; ++l) {
    gains[l] = gainSchedule(xi[l], dt, longest);
    transient = std::max(transient, gains[l].size());
  }
  alignas(32) double k0[kLanes], k1[kLanes], k2[kLanes];
  alignas(32) double x0[kLanes], x1[kLanes], x2[kLanes], s_v[kLanes], s_a[kLanes], v_a[kLanes], prev_acc[kLanes],
      sum[kLanes];
  for (int l = 0; l < kLanes; ++l) sum[l] = 0;
  const double wj = p.w_jerk, wa = p.w_acc;
  const double* y = t.measured.data();
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s], end = segmentEnd(t, s);
    if (begin >= end) continue;
    // the segment's first sample: the prior (s0, 0, 0); every integral starts there; contributes 0
    for (int l = 0; l < kLanes; ++l) {
      x0[l] = y[begin], x1[l] = 0, x2[l] = 0;
      s_v[l] = s_a[l] = y[begin];
      v_a[l] = 0;
      prev_acc[l] = 0;
    }
    long since_restart = 0;
    auto sample = [&](std::size_t k) {
      const double yk = y[k];
      const bool restart = ++since_restart >= window;  // the integrals restart from the measurement
      if (restart) since_restart = 0;
      for (int l = 0; l < kLanes; ++l) {
        // predict with the constant-acceleration model, correct with the encoder reading
        const double p0 = x0[l] + dt * x1[l], p1 = x1[l] + dt * x2[l], p2 = x2[l];
        const double innovation = yk - p0;
        x0[l] = p0 + k0[l] * innovation;
        x1[l] = p1 + k1[l] * innovation;
        x2[l] = p2 + k2[l] * innovation;
        const double acc = x2[l];
        if (restart) {
          s_v[l] = s_a[l] = yk;
          v_a[l] = x1[l];
        } else {
          s_v[l] += dt * x1[l];  // ŝ^v: position integrated from the estimated velocity
          v_a[l] += dt * acc;    // ŝ^a: integrated twice from the estimated acceleration
          s_a[l] += dt * v_a[l];
        }
        const double jerk = (acc - prev_acc[l]) / dt;
        prev_acc[l] = acc;
        const double e = yk - x0[l], ev = yk - s_v[l], ea = yk - s_a[l];
        // paper eq. kf_ga_of: G_i = -(w_j jerk² + w_a acc² + (s - ŝ)² + (s - ŝ^v)² + (s - ŝ^a)²)
        sum[l] -= wj * jerk * jerk + wa * acc * acc + e * e + ev * ev + ea * ea;
      }
    };
    std::size_t k = begin + 1;
    for (; k < end && k - begin - 1 < transient; ++k) {  // some lane's gain still changes
      const std::size_t i = k - begin - 1;
      for (int l = 0; l < kLanes; ++l) {
        const auto& g = gains[l][std::min(i, gains[l].size() - 1)];
        k0[l] = g[0], k1[l] = g[1], k2[l] = g[2];
      }
      sample(k);
    }
    for (int l = 0; l < kLanes; ++l) {
      const auto& g = gains[l].back();
      k0[l] = g[0], k1[l] = g[1], k2[l] = g[2];
    }
    for (; k < end; ++k) sample(k);  // every lane at its constant steady-state gain
  }
  for (int l = 0; l < kLanes; ++l) out[l] = sum[l];
}

}  // namespace

std::vector<double> objectives(const std::vector<estimation::KalmanParams>& xi, const JointTrack& t,
                               const ObjectiveParams& p) {
  constexpr int kLanes = 4;
  std::vector<double> g(xi.size());
  std::size_t i = 0;
  for (; i + kLanes <= xi.size(); i += kLanes) objectiveLanes<kLanes>(&xi[i], t, p, &g[i]);
  for (; i < xi.size(); ++i) objectiveLanes<1>(&xi[i], t, p, &g[i]);
  return g;
}

double objective(const estimation::KalmanParams& xi, const JointTrack& t, const ObjectiveParams& p) {
  double g = 0;
  objectiveLanes<1>(&xi, t, p, &g);
  return g;
}

std::vector<double> kalmanVelocity(const estimation::KalmanParams& xi, const JointTrack& t) {
  std::vector<double> v(t.measured.size());
  runFilter(xi, t, [&](std::size_t k, const estimation::JointKalmanFilter& kf, bool) { v[k] = kf.velocity(); });
  return v;
}

std::vector<double> finiteDifferenceVelocity(const JointTrack& t, int window) {
  std::vector<double> v(t.measured.size(), 0.0);
  for (std::size_t s = 0; s < t.segment_starts.size(); ++s) {
    const std::size_t begin = t.segment_starts[s], end = segmentEnd(t, s);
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
    const std::size_t end = segmentEnd(t, s);
    for (std::size_t k = begin; k < end; ++k, ++count) sum += std::pow(estimate[k] - t.true_velocity[k], 2);
  }
  return count ? std::sqrt(sum / count) : 0.0;
}

double plainObjective(const estimation::KalmanParams& xi, const JointTrack& t, const ObjectiveParams& p) {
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

}  // namespace stylewalk::tuning
