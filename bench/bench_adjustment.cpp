// Scenario benchmark of the centroidal NMPC (prints its figures; not a timed test).
// Run: build/bench/bench_adjustment [seconds=30] [config.toml]
// Solves the NMPC every T_MPC along the model-based plan (no physics), from the state the previous solution
// predicted (the rhp feedback), warm-started and cold, and prints solve time (median, p99, max), iterations
// and the problem size, and a profile of where the time goes (our callbacks vs Ipopt and its linear solver:
// ours by default, MUMPS with a config file holding [adjustment] linear_solver = "mumps"). Undisturbed,
// the adjusted steps should stay on the nominal ones; the largest step adjustment and the largest planned
// angular momentum show how far they do not. The config file's [adjustment] keys set the NMPC (weights,
// knots, sampling time; no other keys); the defaults otherwise.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "stylewalk/adjustment/CentroidalMpc.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/io/Config.hpp"

namespace sw = stylewalk;

namespace {
struct Stats {
  std::vector<double> ms;
  std::vector<int> iters;
  int failures = 0;
  double max_adjustment = 0, max_ang_mom = 0;
  double total_ms = 0, functions_ms = 0, jacobian_ms = 0, hessian_ms = 0;
  long total_iterations = 0;
  void add(const sw::adjustment::MpcSolution& sol) {
    ms.push_back(sol.solve_ms);
    iters.push_back(sol.iterations);
    failures += !sol.ok;
    total_ms += sol.solve_ms, functions_ms += sol.functions_ms, jacobian_ms += sol.jacobian_ms;
    hessian_ms += sol.hessian_ms, total_iterations += sol.iterations;
    if (sol.ok)
      for (const auto& h : sol.ang_mom) max_ang_mom = std::max(max_ang_mom, h.norm());
  }
  void print(const char* name) {
    std::sort(ms.begin(), ms.end());
    std::vector<int> it = iters;
    std::sort(it.begin(), it.end());
    std::printf("%-5s solves %zu  median %.1f ms  p99 %.1f ms  max %.1f ms  iterations median %d p99 %d max %d  failures %d  largest step adjustment %.3f m  largest |h| %.3f m^2/s\n",
                name, ms.size(), ms[ms.size() / 2], ms[ms.size() * 99 / 100], ms.back(), it[it.size() / 2], it[it.size() * 99 / 100], it.back(),
                failures, max_adjustment, max_ang_mom);
    const double rest = total_ms - functions_ms - jacobian_ms - hessian_ms;
    std::printf("      profile: %.2f ms per iteration; objective+gradient+constraints %.1f %%, Jacobian %.1f %%, "
                "Hessian %.1f %%, Ipopt + linear solver (KKT factorisation and solves, line search) %.1f %%\n",
                total_ms / std::max(1L, total_iterations), 100 * functions_ms / total_ms, 100 * jacobian_ms / total_ms,
                100 * hessian_ms / total_ms, 100 * rest / total_ms);
  }
};
}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 30.0;
  sw::adjustment::CentroidalMpcParams params;
  try {
    sw::io::Config config = argc > 2 ? sw::io::Config::fromFile(argv[2]) : sw::io::Config();
    params = sw::adjustment::CentroidalMpcParams::fromConfig(config);
    config.rejectUnknown();  // the file may hold NMPC keys only: a typo is an error, not a default
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_adjustment: %s\n", e.what());
    return 1;
  }
  const auto plan = sw::generation::planFromStandingPosture({}, sw::robot::loadModel(sw::robot::defaultModelPath()));
  for (bool cold : {false, true}) {
    sw::adjustment::CentroidalMpc mpc(params);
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
      st.add(sol);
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
