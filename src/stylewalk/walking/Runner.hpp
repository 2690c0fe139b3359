#pragma once
// The closed-loop runner: plant + controller + scripted pushes, in lockstep (or paced to the wall clock),
// writing the tick log and summary.json of a run (schema in the README).
#include <atomic>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "stylewalk/sim/Plant.hpp"
#include "stylewalk/walking/Controller.hpp"

namespace stylewalk::walking {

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
  // Live runs (`stylewalk play`): called before every tick's control step, on the run's thread (a push put in
  // `new_pushes` is given to the plant and reported with the others), and after every logged row, with it.
  std::function<void(sim::Plant& plant, std::vector<sim::Push>& new_pushes)> before_tick;
  std::function<void(const sim::Plant& plant, const std::vector<double>& row)> after_row;
};

// The columns of a run's log.csv with this controller (what after_row's rows hold).
std::vector<std::string> runLogColumns(const Controller& controller);

// Runs from the plant's current state; returns the summary it wrote to out/summary.json.
nlohmann::json run(sim::Plant& plant, Controller& controller, const RunOptions& options);

}  // namespace stylewalk::walking
