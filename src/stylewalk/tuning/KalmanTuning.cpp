#include "stylewalk/tuning/KalmanTuning.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>

#include <time.h>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

namespace stylewalk::tuning {

TuningParams TuningParams::fromConfig(io::Config& c) {
  TuningParams p;
  io::ConfigGroup g = c.group("estimation.tuning");
  p.ga.generations = g.integer("generations", p.ga.generations, 1, 100000);
  p.population = g.integer("population", p.population, 4, 100000);
  p.ga.parents = g.integer("parents", p.ga.parents, 2, 100000);
  p.ga.tournament = g.integer("tournament", p.ga.tournament, 1, 1000);
  p.ga.mutation_rate = g.number("mutation_rate", p.ga.mutation_rate, 0, 1);
  p.ga.mutation_range = g.number("mutation_range", p.ga.mutation_range, 0, 100);
  p.ga.elitism = g.number("elitism", p.ga.elitism, 0, 0.9);
  p.seed = g.integer("seed", p.seed, 0, 1 << 30);
  p.threads = g.integer("threads", p.threads, 1, 256);
  p.objective = ObjectiveParams::fromConfig(c);
  return p;
}

const char* methodName(Method m) { return m == Method::PaperGa ? "paper_ga" : m == Method::Cmaes ? "cmaes" : "de"; }

KalmanTuningProblem::KalmanTuningProblem(std::shared_ptr<const JointTrack> track, const TuningParams& p)
    : track_(std::move(track)), p_(p) {}

estimation::KalmanParams KalmanTuningProblem::decode(const pagmo::vector_double& x) {
  Eigen::Matrix<double, estimation::KalmanParams::kSize, 1> xi;
  for (int k = 0; k < xi.size(); ++k) xi[k] = std::pow(10.0, x[k]);
  return estimation::KalmanParams::fromVector(xi);
}

pagmo::vector_double KalmanTuningProblem::fitness(const pagmo::vector_double& x) const {
  return {-objective(decode(x), *track_, p_.objective)};
}

pagmo::vector_double KalmanTuningProblem::batch_fitness(const pagmo::vector_double& dvs) const {
  constexpr std::size_t n = estimation::KalmanParams::kSize;
  std::vector<estimation::KalmanParams> xi;
  for (std::size_t i = 0; i + n <= dvs.size(); i += n) xi.push_back(decode({dvs.begin() + i, dvs.begin() + i + n}));
  auto g = objectives(xi, *track_, p_.objective);
  for (double& v : g) v = -v;
  return g;
}

std::pair<pagmo::vector_double, pagmo::vector_double> KalmanTuningProblem::get_bounds() const {
  return {{p_.log10_lower.begin(), p_.log10_lower.end()}, {p_.log10_upper.begin(), p_.log10_upper.end()}};
}

namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

pagmo::algorithm makeAlgorithm(Method m, const TuningParams& p, unsigned seed, PaperGa ga) {
  switch (m) {
    case Method::Cmaes:  // same budget: population x generations evaluations
      return pagmo::algorithm(pagmo::cmaes(p.ga.generations, -1, -1, -1, -1, 0.5, 1e-12, 1e-12, false, true, seed));
    case Method::De:
      return pagmo::algorithm(pagmo::de(p.ga.generations, 0.8, 0.9, 2, 1e-12, 1e-12, seed));
    default:
      return pagmo::algorithm(std::move(ga));
  }
}

}  // namespace

JointResult tuneJoint(const JointTrack& track, int joint, const TuningParams& p, Method m,
                      const std::function<void(unsigned)>& on_generation) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = threadCpuSeconds();
  const unsigned seed = p.seed + static_cast<unsigned>(joint);
  pagmo::problem prob(KalmanTuningProblem(std::make_shared<const JointTrack>(track), p));
  pagmo::population pop(prob, p.population, seed);
  PaperGa ga(p.ga, seed);
  if (on_generation) ga.onGeneration([&](unsigned g, double) { on_generation(g); });
  pagmo::algorithm algo = makeAlgorithm(m, p, seed, ga);
  pop = algo.evolve(pop);
  JointResult r;
  r.joint = joint;
  r.method = m;
  r.xi = KalmanTuningProblem::decode(pop.champion_x());
  r.best_g = -pop.champion_f()[0];
  if (const auto* g = algo.extract<PaperGa>()) {
    for (double f : g->history()) r.history.push_back(-f);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_seconds = threadCpuSeconds() - cpu_start;
  if (!track.true_velocity.empty()) {
    const std::size_t skip = 500;  // the filter's start-up, 0.5 s at 1 kHz
    r.kf_velocity_rmse = velocityRmse(kalmanVelocity(r.xi, track), track, skip);
    r.fd_velocity_rmse = 1e300;
    for (int ms : {1, 2, 5, 10, 20}) {
      const int n = std::max(1, static_cast<int>(std::lround(ms * 1e-3 / track.dt)));
      const double e = velocityRmse(finiteDifferenceVelocity(track, n), track, skip);
      if (e < r.fd_velocity_rmse) r.fd_velocity_rmse = e, r.fd_window_ms = ms;
    }
  }
  return r;
}

std::vector<JointResult> tuneJoints(const JointDataset& d, const std::vector<int>& joints, const TuningParams& p,
                                    const std::vector<Method>& methods, io::ProgressBar* progress) {
  std::vector<JointResult> results(joints.size() * methods.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> generations{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (std::size_t t; (t = next++) < results.size();) {
      try {
        const std::size_t j = t / methods.size();
        const auto track = d.track(joints[j]);
        const std::string name(robot::kJointNames[joints[j]]);
        results[t] = tuneJoint(track, joints[j], p, methods[t % methods.size()], [&](unsigned) {
          if (progress) progress->update(++generations, name);
        });
      } catch (...) {
        std::lock_guard lock(error_mutex);
        error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < p.threads; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

}  // namespace stylewalk::tuning
