// Scenario benchmark of the centroidal NMPC (prints its figures; not a timed test).
// Run: build/bench/bench_adjustment [seconds=30]
// Solves the NMPC every T_MPC along the model-based plan (no physics), from the state the previous solution
// predicted (the rhp feedback), warm-started and cold, and prints solve time (median, p99, max), iterations
// and the problem size. Undisturbed, the adjusted steps should stay on the nominal ones.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "stylewalk/adjustment/CentroidalMpc.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"

namespace sw = stylewalk;

namespace {
struct Stats {
  std::vector<double> ms;
  std::vector<int> iters;
  int failures = 0;
  double max_adjustment = 0;
  void print(const char* name) {
    std::sort(ms.begin(), ms.end());
    std::vector<int> it = iters;
    std::sort(it.begin(), it.end());
    std::printf("%-5s solves %zu  median %.1f ms  p99 %.1f ms  max %.1f ms  iterations median %d max %d  failures %d  largest step adjustment %.3f m\n",
                name, ms.size(), ms[ms.size() / 2], ms[ms.size() * 99 / 100], ms.back(), it[it.size() / 2], it.back(),
                failures, max_adjustment);
  }
};
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  const auto plan = sw::generation::planFromStandingPosture({}, sw::robot::loadModel(sw::robot::defaultModelPath()));
  for (bool cold : {false, true}) {
    sw::adjustment::CentroidalMpc mpc;
    mpc.setColdStart(cold);
    if (!cold) {
      std::printf("problem: N %d, T %.3f s, %d variables, %d constraints, %d Jacobian and %d Hessian non-zeros\n",
                  mpc.params().knots, mpc.params().sampling_time, mpc.variables(), mpc.constraints(),
                  mpc.jacobianNonzeros(), mpc.hessianNonzeros());
    }
    sw::control::ContactSequence adjusted[2] = {plan.plan.feet[0], plan.plan.feet[1]};
    Stats st;
    sw::adjustment::MpcState state;
    const auto r0 = plan.plan.centroidal.at(0);
    state.com = r0.com, state.com_vel = r0.com_vel;
    const double T = mpc.params().sampling_time;
    for (double t = 0; t < std::min(seconds, plan.end_time); t += T) {
      const auto& sol = mpc.solve(t, state, plan.plan, adjusted);
      st.ms.push_back(sol.solve_ms);
      st.iters.push_back(sol.iterations);
      st.failures += !sol.ok;
      for (int i = 0; i < 2; ++i) {
        if (!sol.ok || sol.landing_step[i] < 0) continue;
        st.max_adjustment = std::max(st.max_adjustment,
            (sol.landing[i] - plan.plan.feet[i].steps[sol.landing_step[i]].position).head<2>().norm());
        if (adjusted[i].steps[sol.landing_step[i]].t_on > t) adjusted[i].steps[sol.landing_step[i]].position = sol.landing[i];
      }
      state.com = sol.com[1], state.com_vel = sol.com_vel[1], state.ang_mom = sol.ang_mom[1];
    }
    st.print(cold ? "cold" : "warm");
  }
  return 0;
}
