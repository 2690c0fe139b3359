// The layers in their threads (`--realtime`). The NMPC's thread: the hand-over gives exactly the solutions of the
// same solves made in the calling thread, the caller never waits, and the worker reads its own copies of the
// inputs (changing the caller's plan during a solve changes nothing). Then a paced run of the whole stack.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/walking/Adjustment.hpp"
#include "stylewalk/walking/AsyncAdjustment.hpp"
#include "stylewalk/walking/Runner.hpp"
#include "stylewalk/walking/Walking.hpp"

namespace sw = stylewalk;

namespace {
sw::adjustment::MpcState referenceState(const sw::control::Plan& plan, double t) {
  sw::adjustment::MpcState s;
  const auto r = plan.centroidal.at(t);
  s.com = r.com, s.com_vel = r.com_vel;
  return s;
}
}  // namespace

TEST(AsyncAdjustment, SolvesInItsThreadAsInTheCaller) {
  const auto simple = sw::generation::planFromStandingPosture({}, sw::robot::loadModel(sw::robot::defaultModelPath()));
  sw::control::Plan plan = simple.plan;
  sw::control::ContactSequence adjusted[2] = {plan.feet[0], plan.feet[1]};
  sw::adjustment::CentroidalMpc inline_mpc, threaded_mpc;  // same parameters, same warm-start history
  sw::walking::AsyncAdjustment async(threaded_mpc, plan);
  EXPECT_FALSE(async.busy());
  EXPECT_EQ(async.ready(), nullptr);
  for (const double t : {1.6, 1.65, 1.7, 1.75}) {
    const sw::adjustment::MpcSolution expected = inline_mpc.solve(t, referenceState(plan, t), plan, adjusted);
    async.request(t, referenceState(plan, t), inline_mpc.params().max_iterations, plan, adjusted);
    EXPECT_TRUE(async.busy());
    // the caller's plan may change while the worker solves: it has its own copy
    const sw::control::Plan saved = plan;
    for (auto& s : plan.feet[0].steps) s.position.x() += 1.0;
    const sw::adjustment::MpcSolution* sol = nullptr;
    for (int k = 0; k < 100000 && !(sol = async.ready()); ++k) std::this_thread::sleep_for(std::chrono::microseconds(50));
    ASSERT_NE(sol, nullptr) << t;
    plan = saved;
    EXPECT_FALSE(async.busy());
    EXPECT_EQ(sol->ok, expected.ok) << t;
    EXPECT_EQ(sol->iterations, expected.iterations) << t;
    EXPECT_DOUBLE_EQ(async.time(), t);
    EXPECT_GT(async.solveMs(), 0.0);
    ASSERT_EQ(sol->com.size(), expected.com.size());
    for (size_t k = 0; k < expected.com.size(); ++k) EXPECT_EQ(sol->com[k], expected.com[k]) << t << " knot " << k;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(sol->landing_step[i], expected.landing_step[i]);
      EXPECT_EQ(sol->landing[i], expected.landing[i]);
    }
  }
  // wait() returns with a solve in flight finished (the end of a run)
  async.request(1.8, referenceState(plan, 1.8), 30, plan, adjusted);
  async.wait();
  EXPECT_NE(async.ready(), nullptr);
}

// A threaded Adjustment solves once on the plan's start when it is made (Ipopt's first solve, before a paced run's
// clock): that solve is neither timed nor applied, and the run's first solve is the first one counted.
TEST(AsyncAdjustment, TheWarmUpSolveIsNeitherTimedNorApplied) {
  const auto simple = sw::generation::planFromStandingPosture({}, sw::robot::loadModel(sw::robot::defaultModelPath()));
  const sw::control::Plan nominal = simple.plan;
  sw::control::Plan control = nominal;
  sw::walking::AdjustmentParams p;
  p.threaded = true;
  sw::walking::Adjustment adjustment(p, 0.002, nominal);
  EXPECT_EQ(adjustment.timing().summary()["calls"].get<long>(), 0);
  EXPECT_EQ(adjustment.failedSolves(), 0);
  const auto r = nominal.centroidal.at(0.0);
  const sw::walking::AdjustmentFeedback fb{r.com, r.com_vel, r.ang_mom, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  adjustment.step(0.0, fb, nominal, control);  // hands the run's first solve over; no solution is there to apply
  EXPECT_EQ(control.centroidal.samples.size(), nominal.centroidal.samples.size());
  EXPECT_EQ(control.centroidal.t0, nominal.centroidal.t0);
  adjustment.finish();
  EXPECT_EQ(adjustment.timing().summary()["calls"].get<long>(), 1);
}

TEST(RealtimeWalk, TheLayersRunInTheirThreadsPacedToTheWallClock) {
  // the whole stack paced (RunOptions::realtime) with the NMPC in its thread (WalkingParams::threaded) and the
  // MANN merged when its thread has it: solves and trajectories come back and are counted. Whether it walks
  // depends on the machine's speed, so nothing here asserts the outcome (lockstep tests do that).
  sw::walking::WalkingParams params;
  params.planner_kind = sw::walking::PlannerKind::Mann;
  params.adjust = sw::walking::AdjustMode::Mpc;
  params.mann.generator.spatial_scaling = 0.3;
  params.threaded = true;
  const auto model = sw::robot::loadModel(sw::robot::defaultModelPath());
  sw::sim::Plant plant(model, sw::sim::PlantParams{});
  sw::walking::Walking walker(model, params, plant.params().control_dt);
  sw::walking::RunOptions o;
  o.command = "walk";
  o.duration_s = 2.5;
  o.realtime = true;
  o.out = std::filesystem::temp_directory_path() / "stylewalk_realtime_walk";
  std::filesystem::remove_all(o.out);
  const auto s = sw::walking::run(plant, walker, o);
  EXPECT_TRUE(s["realtime"].get<bool>());
  EXPECT_GT(s["timing"]["adjustment"]["calls"].get<int>(), 0);  // the first solve is handed over at the first tick
  EXPECT_GE(s["mann"]["regenerations"].get<int>(), 1);  // the first trajectory was requested 1.5 s before it is due
  EXPECT_EQ(s["timing"]["generation"]["calls"], s["mann"]["regenerations"]);
  for (const char* layer : {"control", "adjustment", "generation"})
    EXPECT_TRUE(s["deadline_misses"][layer].is_number_integer()) << layer;
}
