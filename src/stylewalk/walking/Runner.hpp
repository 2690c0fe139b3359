#pragma once
// The closed-loop runner: plant + controller + scripted pushes, in lockstep (or paced to the wall clock),
// writing the tick log and summary.json of a run (schema in the README).
#include <atomic>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stylewalk/io/Timing.hpp"
#include "stylewalk/sim/Plant.hpp"

namespace stylewalk::walking {

// Anything that turns sensor readings into joint references (positions and velocities) once per control tick.
class Controller {
 public:
  virtual ~Controller() = default;
  virtual void step(const sim::Sensors& sensors, robot::JointVector& s_ref, robot::JointVector& ds_ref) = 0;
  // Per-layer timings the controller keeps itself (the runner adds "control" for the whole tick).
  virtual void addTimings(io::TimingTable&) const {}
  // Extra log columns (names once, values every tick after step()).
  virtual std::vector<std::string> logColumns() const { return {}; }
  virtual void logValues(double*) const {}
  // The true state after each tick up to a fall, for the summary's metrics only (never fed back to the control).
  virtual void observe(const sim::TrueState&) {}
  // Extra summary keys, given the final true state.
  virtual void addSummary(nlohmann::json&, const sim::TrueState&) const {}
  // Joint velocity estimates of the last step() (null: none), compared with the true ones in summary.json.
  struct JointVelocityEstimates {
    const robot::JointVector* kalman = nullptr;
    const robot::JointVector* finite_differences = nullptr;
  };
  virtual JointVelocityEstimates jointVelocityEstimates() const { return {}; }
  // After the last tick, before timings and summary are read: stop or wait for work in other threads.
  virtual void finish() {}
};

struct RunOptions {
  std::string command;            // e.g. "stand"
  double duration_s = 10;
  std::vector<sim::Push> pushes;
  std::filesystem::path out;      // created if missing
  double stop_after_fall_s = 1.0; // the run ends this long after a fall
  double settle_s = 0.5;          // contact statistics ignore the first seconds
  // false (default): lockstep, as fast as it computes; true: each tick starts at its wall-clock time (real-time
  // factor 1; a late tick is followed by the next one at once, so the run catches up)
  bool realtime = false;
  double log_rate_hz = 500;       // rows of log.csv per simulated second (at most one per control tick)
  nlohmann::json extra = nlohmann::json::object();  // merged into summary.json
  std::ostream* progress = nullptr;  // a progress line: simulated time, real-time factor, pushes, a fall (null: none)
  // Set elsewhere (e.g. to a signal's number by its handler) to end the run early: the log so far is kept and
  // the summary gets "interrupted" (the signal) and its time
  const std::atomic<int>* interrupt = nullptr;
};

// Runs from the plant's current state; returns the summary it wrote to out/summary.json.
nlohmann::json run(sim::Plant& plant, Controller& controller, const RunOptions& options);

}  // namespace stylewalk::walking
