#include "config_keys.hpp"

#include "stylewalk/estimation/JointKalmanFilter.hpp"
#include "stylewalk/generation/MannGenerator.hpp"
#include "stylewalk/learn/Training.hpp"
#include "stylewalk/mocap/DatasetBuilder.hpp"
#include "stylewalk/robot/MujocoModel.hpp"
#include "stylewalk/sim/Push.hpp"
#include "stylewalk/tuning/KalmanTuning.hpp"
#include "stylewalk/sim/Plant.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

void acceptEveryKey(sw::io::Config& c) {
  c.path("model.path", sw::robot::defaultModelPath());
  sw::sim::PlantParams::fromConfig(c);
  sw::sim::pushesFromConfig(c);
  sw::walking::WalkingParams::fromConfig(c);
  sw::learn::TrainParams::fromConfig(c);
  sw::generation::MannGeneratorParams::fromConfig(c);
  sw::mocap::RetargetParams::fromConfig(c);
  sw::mocap::DatasetParams::fromConfig(c);
  sw::estimation::JointKalmanParams::fromConfig(c);
  sw::tuning::TuningParams::fromConfig(c);
}
