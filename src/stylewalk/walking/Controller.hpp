#pragma once
// The interface between a robot (simulated: walking::run and sim::Plant; or real) and the walking stack: sensor
// readings in, joint references out, once per control tick. No simulator in it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Timing.hpp"
#include "stylewalk/robot/State.hpp"

namespace stylewalk::walking {

// Anything that turns sensor readings into joint references (positions and velocities) once per control tick.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void step(const robot::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) = 0;
  // Per-layer timings the controller keeps itself (the runner adds "control" for the whole tick).
  virtual void addTimings(io::TimingTable&) const {}
  // Extra log columns (names once, values every tick after step()).
  virtual std::vector<std::string> logColumns() const { return {}; }
  virtual void logValues(double*) const {}
  // The true state after each tick up to a fall, for the summary's metrics only (never fed back to the control).
  virtual void observe(const robot::TrueState&) {}
  // Extra summary keys, given the final true state.
  virtual void addSummary(nlohmann::json&, const robot::TrueState&) const {}
  // Joint velocity estimates of the last step() (null: none), compared with the true ones in summary.json.
  struct JointVelocityEstimates {
    const robot::JointVector* kalman = nullptr;
    const robot::JointVector* finite_differences = nullptr;
  };

  virtual JointVelocityEstimates jointVelocityEstimates() const { return {}; }
  // After the last tick, before timings and summary are read: stop or wait for work in other threads.
  virtual void finish() {}
};

}  // namespace stylewalk::walking
