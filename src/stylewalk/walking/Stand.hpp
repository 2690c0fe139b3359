#pragma once
// `stylewalk stand`: hold the initial walking posture under position control.
#include "stylewalk/walking/Controller.hpp"

namespace stylewalk::walking {

class StandController : public Controller {
 public:
  explicit StandController(const robot::JointVector& posture) : posture_(posture) {}
  void step(const robot::Sensors&, robot::JointVector& s_ref, robot::JointVector& ds_ref) override {
    s_ref = posture_;
    ds_ref.setZero();
  }

 private:
  robot::JointVector posture_;
};

}  // namespace stylewalk::walking
