#include "stylewalk/generation/MannSchedule.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

namespace stylewalk::generation {

void ContactTriggerParams::validate() const {
  if (release_height < contact_height) {
    throw io::InputError("contact trigger: release_height must be >= contact_height");
  }
  if (release_speed < 0 || contact_speed < 0 || (release_speed > 0 && contact_speed > release_speed)) {
    throw io::InputError("contact trigger: contact_speed must be within [0, release_speed]");
  }
  if (switch_on_after < 0 || switch_off_after < 0) throw io::InputError("contact trigger: switch_on_after and switch_off_after must be >= 0");
}

ContactTrigger::ContactTrigger(const ContactTriggerParams& p, bool in_contact) : p_(p), state_(in_contact) {
  p_.validate();
}

bool ContactTrigger::update(double height, double speed, double dt) {
  const bool sliding = p_.release_speed > 0 && speed > (state_ ? p_.release_speed : p_.contact_speed);
  const bool crossing = state_ ? height > p_.release_height || sliding : height <= p_.contact_height && !sliding;
  pending_ = crossing ? pending_ + dt : 0.0;
  // a small tolerance so that e.g. 2 steps of 0.02 s count as the 0.04 s the authors ask
  if (crossing && pending_ >= (state_ ? p_.switch_off_after : p_.switch_on_after) - 1e-9) {
    state_ = !state_;
    pending_ = 0;
  }
  return state_;
}

RegenerationSchedule regenerationSchedule(double mpc_period, double network_period, double time_scaling) {
  if (!(mpc_period > 0) || !(network_period > 0) || !(time_scaling > 0)) {
    throw io::InputError("regeneration schedule: T_MPC, T_DNN and the time scaling must be positive");
  }
  const long mpc_us = std::lround(mpc_period * 1e6), step_us = std::lround(network_period * time_scaling * 1e6);
  const long period_us = std::lcm(mpc_us, step_us);
  return {static_cast<double>(period_us) * 1e-6, static_cast<int>(period_us / step_us)};
}

std::vector<Eigen::VectorXd> resampleLinear(const std::vector<Eigen::VectorXd>& knots, double dt_in, double dt_out,
                                            double duration) {
  if (knots.empty() || !(dt_in > 0) || !(dt_out > 0) || duration < 0) {
    throw std::invalid_argument("resampleLinear: no knots or a non-positive period");
  }
  const long n = static_cast<long>(std::floor(duration / dt_out + 1e-9)) + 1;
  std::vector<Eigen::VectorXd> out;
  out.reserve(static_cast<size_t>(n));
  for (long k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) * dt_out / dt_in;
    const long i = static_cast<long>(std::floor(s + 1e-9));
    if (i + 1 >= static_cast<long>(knots.size())) {
      out.push_back(knots.back());
      continue;
    }
    const double a = std::max(0.0, s - static_cast<double>(i));
    out.push_back((1 - a) * knots[static_cast<size_t>(i)] + a * knots[static_cast<size_t>(i) + 1]);
  }
  return out;
}

}  // namespace stylewalk::generation
