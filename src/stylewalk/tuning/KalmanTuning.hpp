#pragma once
// GA tuning of the joint Kalman filters (paper eq. kf_tuning: ξ* = argmax 𝒢(ξ)), one joint at a time, joints
// in parallel. The genes are log10 ξ (ξ spans many decades); pagmo minimises -𝒢.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "stylewalk/io/Progress.hpp"
#include "stylewalk/tuning/JointDataset.hpp"
#include "stylewalk/tuning/PaperGa.hpp"

namespace stylewalk::tuning {

struct TuningParams {
  PaperGaParams ga;
  unsigned population = 120;
  unsigned seed = 1;  // joint j uses seed + j: results do not depend on the thread schedule
  int threads = 2;    // joints tuned at once
  // log10 bounds of (λ, Q11, Q22, Q33, R)
  std::array<double, estimation::KalmanParams::kSize> log10_lower = {-8, -16, -12, -8, -12};
  std::array<double, estimation::KalmanParams::kSize> log10_upper = {2, -4, 0, 4, -4};
  ObjectiveParams objective;
  static TuningParams fromConfig(io::Config& c);  // [estimation.tuning]
};

enum class Method { PaperGa, Cmaes, De };
const char* methodName(Method m);

// pagmo user-defined problem: fitness = -𝒢(10^x) of one joint.
class KalmanTuningProblem {
 public:
  KalmanTuningProblem() = default;
  KalmanTuningProblem(std::shared_ptr<const JointTrack> track, const TuningParams& p);
  pagmo::vector_double fitness(const pagmo::vector_double& x) const;
  // Fitness of several decision vectors (concatenated), the filters run four at a time (tuning::objectives).
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const;
  bool has_batch_fitness() const { return true; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const;
  std::string get_name() const { return "KF tuning, paper eq. kf_ga_of"; }
  static estimation::KalmanParams decode(const pagmo::vector_double& x);

 private:
  std::shared_ptr<const JointTrack> track_;
  TuningParams p_;
};

struct JointResult {
  int joint = 0;
  Method method = Method::PaperGa;
  estimation::KalmanParams xi;
  double best_g = 0;                 // 𝒢(ξ*)
  std::vector<double> history;       // best 𝒢 of the initial population and after each generation (paper GA)
  double seconds = 0;                // wall time of this joint's optimisation
  double cpu_seconds = 0;            // CPU time of it (its thread): what it costs on a machine shared with others
  double kf_velocity_rmse = 0, fd_velocity_rmse = 0;  // rad/s against the true velocity
  int fd_window_ms = 0;              // the best finite-difference window (1, 2, 5, 10, 20 ms)
};

// Tunes one joint with one method; on_generation(gen) is called after each generation of the paper GA.
JointResult tuneJoint(const JointTrack& track, int joint, const TuningParams& p, Method m,
                      const std::function<void(unsigned)>& on_generation = {});
// Every joint in `joints` with each method of `methods`, p.threads joints at once; progress counts generations
// of the paper GA.
std::vector<JointResult> tuneJoints(const JointDataset& d, const std::vector<int>& joints, const TuningParams& p,
                                    const std::vector<Method>& methods, io::ProgressBar* progress);

}  // namespace stylewalk::tuning
