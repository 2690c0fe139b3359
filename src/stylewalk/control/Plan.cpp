#include "stylewalk/control/Plan.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace stylewalk::control {

int ContactSequence::activeAt(double t) const {
  for (size_t i = 0; i < steps.size(); ++i)
    if (t >= steps[i].t_on && t < steps[i].t_off) return static_cast<int>(i);
  return -1;
}

int ContactSequence::nextAfter(double t) const {
  for (size_t i = 0; i < steps.size(); ++i)
    if (steps[i].t_on > t) return static_cast<int>(i);
  return -1;
}

int ContactSequence::lastStartedBy(double t) const {
  int last = -1;
  for (size_t i = 0; i < steps.size() && steps[i].t_on <= t; ++i) last = static_cast<int>(i);
  return last;
}

namespace {
// The sample before t (clamped to the samples) and the weight of the one after it; n >= 2.
std::pair<size_t, double> bracket(double t, double t0, double dt, size_t n) {
  const double x = std::clamp((t - t0) / dt, 0.0, static_cast<double>(n - 1));
  const size_t i = std::min(static_cast<size_t>(x), n - 2);
  return {i, x - static_cast<double>(i)};
}
}  // namespace

robot::JointVector PostureReference::at(double t) const {
  if (samples.size() < 2) return samples.empty() ? robot::JointVector::Zero() : samples.front();
  const auto [i, a] = bracket(t, t0, dt, samples.size());
  return (1 - a) * samples[i] + a * samples[i + 1];
}

robot::JointVector PostureReference::velocity(double t) const {
  if (samples.size() < 2 || t < t0 || t > t0 + dt * static_cast<double>(samples.size() - 1)) return robot::JointVector::Zero();
  const size_t i = bracket(t, t0, dt, samples.size()).first;
  return (samples[i + 1] - samples[i]) / dt;
}

CentroidalSample CentroidalReference::at(double t) const {
  if (samples.size() < 2) return samples.empty() ? CentroidalSample{} : samples.front();
  const auto [i, a] = bracket(t, t0, dt, samples.size());
  const CentroidalSample &p = samples[i], &q = samples[i + 1];
  CentroidalSample s;
  s.com = (1 - a) * p.com + a * q.com;
  s.com_vel = (1 - a) * p.com_vel + a * q.com_vel;
  s.ang_mom = (1 - a) * p.ang_mom + a * q.ang_mom;
  s.zmp = (1 - a) * p.zmp + a * q.zmp;
  return s;
}

}  // namespace stylewalk::control
