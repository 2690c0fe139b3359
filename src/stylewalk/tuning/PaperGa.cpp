#include "stylewalk/tuning/PaperGa.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <pagmo/problem.hpp>

namespace stylewalk::tuning {

std::size_t tournamentSelect(const std::vector<double>& fitness, unsigned k, Rng& rng) {
  std::uniform_int_distribution<std::size_t> pick(0, fitness.size() - 1);
  std::size_t best = pick(rng);
  for (unsigned i = 1; i < k; ++i) {
    const std::size_t c = pick(rng);
    if (fitness[c] < fitness[best]) best = c;
  }
  return best;
}

pagmo::vector_double twoPointCrossover(const pagmo::vector_double& a, const pagmo::vector_double& b, Rng& rng) {
  const std::size_t n = a.size();
  if (n < 3) throw std::invalid_argument("two-point crossover needs at least 3 genes");
  const std::size_t i = std::uniform_int_distribution<std::size_t>(1, n - 2)(rng);
  const std::size_t j = std::uniform_int_distribution<std::size_t>(i + 1, n - 1)(rng);
  pagmo::vector_double child = a;
  std::copy(b.begin() + i, b.begin() + j, child.begin() + i);
  return child;
}

void mutate(pagmo::vector_double& x, const pagmo::vector_double& lb, const pagmo::vector_double& ub, double rate,
            double range, Rng& rng) {
  std::uniform_real_distribution<double> u(0, 1), step(-range, range);
  for (std::size_t g = 0; g < x.size(); ++g) {
    if (u(rng) < rate) x[g] = std::clamp(x[g] + step(rng), lb[g], ub[g]);
  }
}

pagmo::population PaperGa::evolve(pagmo::population pop) const {
  const auto& prob = pop.get_problem();
  const std::size_t n = pop.size();
  const auto [lb, ub] = prob.get_bounds();
  const auto elites = static_cast<std::size_t>(std::lround(p_.elitism * n));
  if (n < 2 || p_.parents < 2 || elites >= n) throw std::invalid_argument("PaperGa: population too small");
  Rng rng(seed_);
  history_.clear();
  const auto fitness = [&pop] {
    std::vector<double> f;
    for (const auto& v : pop.get_f()) f.push_back(v[0]);
    return f;
  };
  history_.push_back(pop.champion_f()[0]);
  for (unsigned gen = 1; gen <= p_.generations; ++gen) {
    const std::vector<double> f = fitness();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&f](std::size_t a, std::size_t b) { return f[a] < f[b]; });
    std::vector<pagmo::vector_double> parents;
    for (unsigned i = 0; i < p_.parents; ++i) parents.push_back(pop.get_x()[tournamentSelect(f, p_.tournament, rng)]);
    // the elites first (unchanged, not re-evaluated), then the children of consecutive parent pairs
    std::vector<pagmo::vector_double> next_x;
    std::vector<pagmo::vector_double> next_f;
    for (std::size_t e = 0; e < elites; ++e) {
      next_x.push_back(pop.get_x()[order[e]]);
      next_f.push_back(pop.get_f()[order[e]]);
    }
    for (std::size_t c = 0; next_x.size() < n; ++c) {
      auto child = twoPointCrossover(parents[c % parents.size()], parents[(c + 1) % parents.size()], rng);
      mutate(child, lb, ub, p_.mutation_rate, p_.mutation_range, rng);
      next_x.push_back(std::move(child));
    }
    // the children's fitness, in one batch when the problem has one (KalmanTuningProblem: several filters in
    // lockstep); the random draws above do not depend on it, so both ways give the same generations
    if (prob.has_batch_fitness()) {
      pagmo::vector_double dvs;
      for (std::size_t i = elites; i < n; ++i) dvs.insert(dvs.end(), next_x[i].begin(), next_x[i].end());
      const auto f = prob.batch_fitness(dvs);
      const std::size_t nf = f.size() / (n - elites);
      for (std::size_t i = 0; i < n - elites; ++i) next_f.emplace_back(f.begin() + i * nf, f.begin() + (i + 1) * nf);
    } else {
      for (std::size_t i = elites; i < n; ++i) next_f.push_back(prob.fitness(next_x[i]));
    }
    for (std::size_t i = 0; i < n; ++i) pop.set_xf(i, next_x[i], next_f[i]);
    history_.push_back(pop.champion_f()[0]);
    if (on_generation_) on_generation_(gen, history_.back());
  }
  return pop;
}

}  // namespace stylewalk::tuning
