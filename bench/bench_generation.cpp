// Scenario benchmark of the trajectory generation (prints its figures; not a timed test).
// Run: build/bench/bench_generation [MODEL.mann] [horizons=300] [threads=1,2]
// One horizon as the paper's closed loop asks it (eta = 3, 1.2 s: 20 network steps, each = input building,
// inference, kinematics of the predicted posture, contacts, scaling), walking forward, from the state at the
// merge index of the previous one: with the given model (default models/mann/default.mann when it exists) and
// with random weights of the authors' shape (124 -> 512 -> 512 -> 91, K = 4); once per inference thread count.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../tests/generation/MannTestModel.hpp"
#include "stylewalk/generation/MannGenerator.hpp"

namespace sw = stylewalk;
namespace gen = sw::generation;

namespace {

void bench(const char* name, gen::MannWeights w, int horizons, int threads) {
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  gen::MannGeneratorParams p;
  p.time_scaling = 3;
  p.horizon = 1.2;
  p.autoregression.inference_threads = threads;
  gen::Mann mann(w, threads);
  gen::MannTrajectoryGenerator g(std::move(w), model, p);
  sw::robot::RobotModel kin(model);
  const auto s0 = sw::robot::initialPosture();
  gen::MannPlanner planner(g, g.initialState(s0, sw::robot::standingBasePose(kin, s0)));
  const auto forward = gen::joystickPreset("forward");
  for (int i = 0; i < 5; ++i) planner.next(forward);  // warm up: buffers at their size
  std::vector<double> ms;
  for (int i = 0; i < horizons; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto& t = planner.next(forward);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (t.knots.size() != 21) std::abort();
  }
  std::sort(ms.begin(), ms.end());
  // the inference alone (the rest of a step is the input, kinematics, contacts and scaling)
  Eigen::VectorXf x = mann.weights().x_mean;
  std::vector<double> us;
  for (int i = 0; i < 2000; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    x[0] += 1e-3f * mann.predict(x)[0];
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  std::printf("%s, %d thread(s): inference alone median %.1f us, p99 %.1f us\n", name, threads, us[us.size() / 2],
              us[us.size() * 99 / 100]);
  std::printf("%s, %d thread(s): one horizon (eta 3, 1.2 s, 20 steps): median %.2f ms, p99 %.2f ms, max %.2f ms "
              "(%.0f us per step)\n",
              name, threads, ms[ms.size() / 2], ms[ms.size() * 99 / 100], ms.back(), 1e3 * ms[ms.size() / 2] / 20);
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path file =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(STYLEWALK_ROOT) / "models/mann/default.mann";
  const int horizons = argc > 2 ? std::atoi(argv[2]) : 300;
  std::vector<int> threads{1, 2};
  if (argc > 3) threads = {std::atoi(argv[3])};
  sw::test::TestModelOptions authors;
  authors.hidden = 512;
  for (int t : threads) {
    if (std::filesystem::exists(file)) bench(file.filename().c_str(), gen::readMann(file), horizons, t);
    bench("random weights, 124 -> 512 -> 512 -> 91, K = 4", sw::test::testMannWeights(authors), horizons, t);
  }
  return 0;
}
