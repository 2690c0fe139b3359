#pragma once
// The closed-loop tests' walk: a fresh plant, the walking stack with `params`, the whole plan (or the MANN's
// duration); the log (log_rate_hz rows per simulated second) and summary land in a temporary folder `name`.
#include <filesystem>
#include <string>

#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace stylewalk::testing {

inline nlohmann::json walk(const walking::WalkingParams& params, const std::string& name, double log_rate_hz = 500) {
  const auto model = robot::loadModel(robot::defaultModelPath());
  sim::Plant plant(model, sim::PlantParams{});
  walking::Walking walker(model, params, plant.params().control_dt);
  walking::RunOptions o;
  o.command = "walk";
  o.duration_s = walker.duration();
  o.log_rate_hz = log_rate_hz;
  o.out = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(o.out);
  return walking::run(plant, walker, o);
}

}  // namespace stylewalk::testing
