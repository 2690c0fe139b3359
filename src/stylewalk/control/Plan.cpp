#include "stylewalk/control/Plan.hpp"

#include <algorithm>
#include <cmath>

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

CentroidalSample CentroidalReference::at(double t) const {
  if (samples.size() < 2) return samples.empty() ? CentroidalSample{} : samples.front();
  const double x = std::clamp((t - t0) / dt, 0.0, static_cast<double>(samples.size() - 1));
  const size_t i = std::min(static_cast<size_t>(x), samples.size() - 2);
  const double a = x - static_cast<double>(i);
  const CentroidalSample &p = samples[i], &q = samples[i + 1];
  CentroidalSample s;
  s.com = (1 - a) * p.com + a * q.com;
  s.com_vel = (1 - a) * p.com_vel + a * q.com_vel;
  s.ang_mom = (1 - a) * p.ang_mom + a * q.ang_mom;
  s.zmp = (1 - a) * p.zmp + a * q.zmp;
  return s;
}

}  // namespace stylewalk::control
