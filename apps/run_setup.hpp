#pragma once
// What every closed-loop subcommand (stand, walk, demo, play) reads and validates before any output is written.
#include <string>
#include <vector>

#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/Plant.hpp"
#include "stylewalk/sim/Push.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace stylewalk::apps {

struct Setup {
  io::Config config;
  robot::MjModelPtr model;
  sim::PlantParams plant;
  walking::WalkingParams walking;
  std::vector<sim::Push> pushes;
};

// `config_file` ("" for the defaults), `push_specs` (--push, after the scenario's [[pushes]]) and `retimed`
// (--retime-push); every key checked, the pushes' bodies too.
Setup loadSetup(const std::string& config_file, const std::vector<std::string>& push_specs,
                const std::vector<std::string>& retimed);

}  // namespace stylewalk::apps
