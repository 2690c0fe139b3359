#pragma once
// Pieces of the system integration of the generated trajectories (paper III-E), each independent of the
// network: contact detection (C1), the regeneration period and merge index (C2), and the first-order
// resampling to the MPC knots (C3).
#include <vector>

#include <Eigen/Core>

#include "stylewalk/io/Config.hpp"  // io::InputError

namespace stylewalk::generation {

// C1: a foot is in contact once its lowest corner has stayed at or below contact_height for
// switch_on_after, and leaves contact once it has stayed above release_height for switch_off_after
// (the authors' Schmitt trigger on the foot height; their values). With a release speed, a foot that slides
// faster than it over the ground leaves contact too, and lands only once it is slower than the contact speed:
// the network's shuffled steps (1-2 cm clearance) then still count as steps.
struct ContactTriggerParams {
  double contact_height = 0.02;    // m (the authors use 0.03 in simulation)
  double release_height = 0.02;    // m, >= contact_height
  double switch_on_after = 0.04;   // s
  double switch_off_after = 0.04;  // s
  double release_speed = 0;        // m/s of the sole's horizontal speed (0: height only, as the authors)
  double contact_speed = 0;        // m/s, <= release_speed (with release_speed > 0)
  void validate() const;  // throws io::InputError naming the field
};

class ContactTrigger {
 public:
  explicit ContactTrigger(const ContactTriggerParams& p, bool in_contact = true);
  // Advances by dt with the foot's lowest corner at `height` and its sole sliding at `speed` (horizontal);
  // returns whether the foot is in contact.
  bool update(double height, double speed, double dt);
  bool inContact() const { return state_; }

 private:
  ContactTriggerParams p_;
  bool state_;
  double pending_ = 0;  // s the foot has been on the other side of the thresholds
};

// C2: the network is iterated every eta * T_DNN of robot time; a new trajectory is generated every
// delta_DNN = lcm(T_MPC, eta * T_DNN), attached at merge index delta_DNN / (eta * T_DNN) of the previous one
// (paper III-E; 50 ms, eta 3 -> 300 ms, index 5; the authors' simulation 60 ms, eta 4 -> 240 ms, index 3).
struct RegenerationSchedule {
  double period = 0;    // s, delta_DNN
  int merge_index = 0;  // network steps from the start of the previous trajectory
};
// Times are rounded to microseconds; throws io::InputError for non-positive ones.
RegenerationSchedule regenerationSchedule(double mpc_period, double network_period, double time_scaling);

// C3: first-order (linear) resampling of knots sampled every dt_in from t = 0 onto t = k dt_out,
// k = 0 .. floor(duration / dt_out); beyond the last knot the last value is held.
std::vector<Eigen::VectorXd> resampleLinear(const std::vector<Eigen::VectorXd>& knots, double dt_in, double dt_out,
                                            double duration);

}  // namespace stylewalk::generation
