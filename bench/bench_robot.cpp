// RobotModel full update and one Plant step. Goals (2-core machine): update <= 30 us, plant step <= 50 us.
// Run: build/bench/bench_robot
#include <benchmark/benchmark.h>

#include "stylewalk/robot/Posture.hpp"
#include "stylewalk/sim/Plant.hpp"

namespace sw = stylewalk;

static void BM_RobotModelFullUpdate(benchmark::State& state) {
  sw::robot::RobotModel model(sw::robot::loadModel(sw::robot::defaultModelPath()));
  const sw::robot::JointVector s = sw::robot::initialPosture();
  const auto H = sw::robot::standingBasePose(model, s);
  const sw::robot::Frame frames[] = {model.frame("l_sole"), model.frame("r_sole"), model.frame("chest"),
                                     model.frame("root_link")};
  sw::robot::Jacobian J, A;
  sw::robot::ComJacobian Jc;
  sw::robot::Vector6d twist;
  twist << 0.1, 0.0, 0.0, 0.0, 0.0, 0.1;
  const sw::robot::JointVector ds = sw::robot::JointVector::Constant(0.1);
  double sink = 0;
  for (auto _ : state) {
    model.setState(H.translation(), Eigen::Quaterniond(H.linear()), twist, s, ds);
    for (auto f : frames) {
      sink += model.framePose(f).translation().x();
      model.frameJacobian(f, J);
      sink += J(0, 0);
    }
    model.comJacobian(Jc);
    model.centroidalMomentumMatrix(A);
    sink += model.comPosition().z() + Jc(0, 0) + (A * model.velocity())(3);
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_RobotModelFullUpdate)->Unit(benchmark::kMicrosecond);

// One physics step (control_dt = physics_dt = 1 ms), standing, with sensor noise and truth extraction.
static void BM_PlantStep(benchmark::State& state) {
  sw::sim::PlantParams p;
  p.control_dt = p.physics_dt;
  sw::sim::Plant plant(sw::robot::loadModel(sw::robot::defaultModelPath()), p);
  const sw::robot::JointVector s = sw::robot::initialPosture();
  for (auto _ : state) plant.step(s);
  state.counters["contacts"] = plant.truth().l_contacts + plant.truth().r_contacts;
}
BENCHMARK(BM_PlantStep)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
