// The 500 Hz trajectory control tick and the IK's QP against Ipopt.
// Run: build/bench/bench_control
//  * BM_ControlTick: one whole tick of the walking controller (legged odometry, swing feet, CoM-ZMP,
//    admittance, QP-IK, integration) while walking the scripted plan in MuJoCo (the plant step is not timed).
//  * BM_IkQp_Ours / BM_IkQp_Ipopt: the same 200 IK QPs recorded while walking, solved by our solver / Ipopt.
//  * BM_StepTiming: one tick of the step timing adaptation with a DCM error beyond its deadband (its QP solved).
#include <benchmark/benchmark.h>

#include <chrono>

#include "../tests/math/IpoptQp.hpp"
#include "stylewalk/adjustment/StepTiming.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace {

struct Recorded {
  std::vector<sw::math::QpProblem> qps;
  std::vector<double> tick_us;
};

// Walks 8 s of the plan; times every controller tick and keeps every 10th IK QP from t = 2 s on.
const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded out;
    const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
    sw::sim::Plant plant(model, sw::sim::PlantParams{});
    sw::walking::Walking walker(model, sw::walking::WalkingParams{}, plant.params().control_dt);
    sw::robot::JointVector s = plant.truth().s, ds = sw::robot::JointVector::Zero();
    for (int k = 0; k < 4000; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      walker.step(plant.sensors(), s, ds);
      out.tick_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      plant.step(s, ds);
      if (k >= 1000 && k % 15 == 0 && out.qps.size() < 200) out.qps.push_back(walker.lastIkProblem());
    }
    return out;
  }();
  return r;
}

void BM_ControlTick(benchmark::State& state) {
  const auto& r = recorded();
  std::vector<double> t = r.tick_us;
  std::sort(t.begin(), t.end());
  for (auto _ : state) benchmark::DoNotOptimize(t.data());
  state.counters["p50_us"] = t[t.size() / 2];
  state.counters["p99_us"] = t[t.size() * 99 / 100];
  state.counters["max_us"] = t.back();
}
BENCHMARK(BM_ControlTick)->Iterations(1);

void BM_IkQp_Ours(benchmark::State& state) {
  const auto& qps = recorded().qps;
  sw::math::QpSolver solver(qps[0].H.rows(), qps[0].A.rows(), qps[0].C.rows());
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(qps[i]));
    i = (i + 1) % qps.size();
  }
}
BENCHMARK(BM_IkQp_Ours)->Unit(benchmark::kMicrosecond);

void BM_IkQp_Ipopt(benchmark::State& state) {
  const auto& qps = recorded().qps;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sw::test::solveWithIpopt(qps[i], 1e-8));
    i = (i + 1) % qps.size();
  }
}
BENCHMARK(BM_IkQp_Ipopt)->Unit(benchmark::kMicrosecond);

void BM_StepTiming(benchmark::State& state) {
  sw::control::Footstep stance, landing;
  stance.t_on = -1, stance.t_off = 0.8;
  landing.position << 0.14, 0.18, 0;
  landing.t_on = 0.6, landing.t_off = 2.0;
  sw::adjustment::StepTimingInput in;
  in.t = 0.2, in.dcm_ref << 0.03, 0.03;
  in.com << 0.09, 0.08;  // 8 cm of DCM error
  in.swing_foot << 0.07, 0.18;
  sw::adjustment::StepTiming st;
  for (auto _ : state) benchmark::DoNotOptimize(st.step(in, &stance, &landing));
}
BENCHMARK(BM_StepTiming)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
