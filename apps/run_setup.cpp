#include "run_setup.hpp"

#include "config_keys.hpp"

namespace stylewalk::apps {

Setup loadSetup(const std::string& config_file, const std::vector<std::string>& push_specs,
                const std::vector<std::string>& retimed) {
  Setup s;
  if (!config_file.empty()) s.config = io::Config::fromFile(config_file);
  s.pushes = sim::pushesFromConfig(s.config);  // the scenario's [[pushes]], then --push adds to them
  for (const auto& r : retimed) sim::retimePush(s.pushes, r);
  for (const auto& p : push_specs) s.pushes.push_back(sim::parsePush(p));
  const auto model_path = s.config.path("model.path", robot::defaultModelPath());
  s.plant = sim::PlantParams::fromConfig(s.config);
  s.walking = walking::WalkingParams::fromConfig(s.config);
  acceptEveryKey(s.config);  // one config file serves every subcommand
  s.config.rejectUnknown();
  s.model = robot::loadModel(model_path);
  sim::checkPushBodies(s.pushes, s.model.get());
  return s;
}

}  // namespace stylewalk::apps
