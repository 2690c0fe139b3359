#pragma once
// The paper's genetic algorithm (PyGAD settings, paper IV) as a pagmo user-defined algorithm: k-tournament
// parent selection, two-point crossover, per-gene random mutation, elitism. pagmo's own sga has neither
// two-point crossover nor a separate parent count (../shared/design/dependencies.md, pagmo section).
#include <functional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <pagmo/population.hpp>
#include <pagmo/types.hpp>

namespace stylewalk::tuning {

struct PaperGaParams {
  unsigned generations = 50;
  unsigned parents = 60;          // parents selected for mating per generation
  unsigned tournament = 4;        // k of the k-tournament
  double mutation_rate = 0.2;     // probability per gene
  double mutation_range = 1.0;    // a mutated gene moves by U(-range, range) (PyGAD's default), clipped to the bounds
  double elitism = 0.1;           // fraction of the population kept as is
};

using Rng = std::mt19937_64;

// Index of the best (lowest fitness: pagmo minimises) of k individuals drawn uniformly with replacement.
std::size_t tournamentSelect(const std::vector<double>& fitness, unsigned k, Rng& rng);
// One child: parent a's genes outside [i, j), parent b's inside, 1 <= i < j <= n - 1 (both parents contribute).
pagmo::vector_double twoPointCrossover(const pagmo::vector_double& a, const pagmo::vector_double& b, Rng& rng);
void mutate(pagmo::vector_double& x, const pagmo::vector_double& lb, const pagmo::vector_double& ub, double rate,
            double range, Rng& rng);

class PaperGa {
 public:
  explicit PaperGa(PaperGaParams p = {}, unsigned seed = 1) : p_(p), seed_(seed) {}
  // Evolves p_.generations generations; the population size is kept.
  pagmo::population evolve(pagmo::population pop) const;
  std::string get_name() const { return "paper GA (k-tournament, two-point crossover, elitism)"; }
  void set_seed(unsigned seed) { seed_ = seed; }
  // Called after each generation with its number (1..generations) and the best fitness.
  void onGeneration(std::function<void(unsigned, double)> f) { on_generation_ = std::move(f); }
  // Best fitness of the initial population and after each generation of the last evolve().
  const std::vector<double>& history() const { return history_; }

 private:
  PaperGaParams p_;
  unsigned seed_;
  std::function<void(unsigned, double)> on_generation_;
  mutable std::vector<double> history_;
};

}  // namespace stylewalk::tuning
