// The paper's GA operators, the GA on the KF objective (improves, plateaus, deterministic), and tune-kf's CLI.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "stylewalk/tuning/KalmanTuning.hpp"

namespace tu = stylewalk::tuning;
namespace fs = std::filesystem;

TEST(PaperGa, TwoPointCrossoverKeepsGenesFromBothParents) {
  tu::Rng rng(3);
  const pagmo::vector_double a = {0, 0, 0, 0, 0}, b = {1, 1, 1, 1, 1};
  for (int t = 0; t < 200; ++t) {
    const auto c = tu::twoPointCrossover(a, b, rng);
    int from_b = 0, switches = 0;
    for (std::size_t g = 0; g < c.size(); ++g) {
      from_b += c[g] == 1;
      if (g > 0) switches += c[g] != c[g - 1];
    }
    EXPECT_GT(from_b, 0);
    EXPECT_LT(from_b, 5);
    EXPECT_EQ(c.front(), 0);  // a's genes around one contiguous run of b's
    EXPECT_EQ(c.back(), 0);
    EXPECT_EQ(switches, 2);
  }
}

TEST(PaperGa, TournamentPicksTheBestOfK) {
  const std::vector<double> f = {5, 3, 9, 1, 7, 2};
  tu::Rng rng(1);
  for (int t = 0; t < 200; ++t) EXPECT_EQ(tu::tournamentSelect(f, 100, rng), 3u);  // k large: always the best
  // k = 1 is a uniform pick; k = 4 picks the best of its draws, so worse individuals are rarer
  int worst_k1 = 0, worst_k4 = 0;
  for (int t = 0; t < 3000; ++t) worst_k1 += tu::tournamentSelect(f, 1, rng) == 2, worst_k4 += tu::tournamentSelect(f, 4, rng) == 2;
  EXPECT_GT(worst_k1, 300);
  EXPECT_LT(worst_k4, 10);
}

namespace {
tu::JointTrack syntheticTrack(unsigned seed) {
  tu::JointTrack t;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1e-4);
  for (int k = 0; k < 4000; ++k) {
    const double time = k * t.dt;
    const double s = 0.3 * std::sin(2 * M_PI * 0.8 * time);
    t.measured.push_back(3.835e-4 * std::round((s + n(rng)) / 3.835e-4));
    t.true_velocity.push_back(0.3 * 2 * M_PI * 0.8 * std::cos(2 * M_PI * 0.8 * time));
  }
  return t;
}
tu::TuningParams smallParams() {
  tu::TuningParams p;
  p.ga.generations = 30;
  p.population = 40;
  p.ga.parents = 20;
  return p;
}
}  // namespace

TEST(KalmanObjective, SharedGainsAndLockstepLanesEqualThePlainFilter) {
  auto track = syntheticTrack(5);
  track.segment_starts = {0, 1500, 1501, 2600};  // restarts, one of a single sample
  const tu::ObjectiveParams p;
  std::vector<stylewalk::estimation::KalmanParams> xi;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  const tu::TuningParams bounds;
  for (int i = 0; i < 7; ++i) {  // a batch of 4 and a remainder of 3; some gains converge slowly (tiny Q, large P0)
    pagmo::vector_double x(5);
    for (int k = 0; k < 5; ++k) x[k] = bounds.log10_lower[k] + u(rng) * (bounds.log10_upper[k] - bounds.log10_lower[k]);
    xi.push_back(tu::KalmanTuningProblem::decode(x));
  }
  xi[2] = {1e2, 1e-16, 1e-12, 1e-8, 1e-4};
  const auto batch = tu::objectives(xi, track, p);
  ASSERT_EQ(batch.size(), xi.size());
  for (std::size_t i = 0; i < xi.size(); ++i) {
    const double plain = tu::plainObjective(xi[i], track, p);
    EXPECT_NEAR(tu::objective(xi[i], track, p), plain, 1e-12 * std::abs(plain)) << i;
    EXPECT_NEAR(batch[i], plain, 1e-12 * std::abs(plain)) << i;
  }
}

TEST(PaperGa, ImprovesThenPlateausKeepsTheBestAndIsDeterministic) {
  const auto track = syntheticTrack(2);
  const auto r = tu::tuneJoint(track, 0, smallParams(), tu::Method::PaperGa);
  ASSERT_EQ(r.history.size(), 31u);
  for (std::size_t g = 1; g < r.history.size(); ++g) EXPECT_GE(r.history[g], r.history[g - 1]);  // elitism
  EXPECT_GT(r.history.back(), r.history.front());
  const double total = r.history.back() - r.history.front();
  EXPECT_LT(r.history.back() - r.history[20], 0.05 * total);  // the last 10 generations add little
  EXPECT_NEAR(r.best_g, tu::objective(r.xi, track, smallParams().objective), 1e-9 * std::abs(r.best_g));
  const auto again = tu::tuneJoint(track, 0, smallParams(), tu::Method::PaperGa);
  EXPECT_EQ(again.history, r.history);
  EXPECT_LT(r.kf_velocity_rmse, r.fd_velocity_rmse);
  std::printf("synthetic: G %.4g -> %.4g, velocity RMSE KF/FD %.3f\n", r.history.front(), r.best_g,
              r.kf_velocity_rmse / r.fd_velocity_rmse);
}

namespace {
int sh(const std::string& cmd) { return std::system((cmd + " > /dev/null 2>&1").c_str()); }
}  // namespace

TEST(TuneKfCli, RecordsTunesAndRejectsBadInput) {
  const fs::path dir = fs::temp_directory_path() / "stylewalk_test_tune_kf";
  fs::remove_all(dir);
  const std::string bin = STYLEWALK_BINARY;
  ASSERT_EQ(sh(bin + " record-joints --out " + (dir / "data").string() + " --duration 3"), 0);
  std::ofstream(dir / "small.toml") << "[estimation.tuning]\ngenerations = 5\npopulation = 16\nparents = 8\n";
  const std::string base = bin + " tune-kf " + (dir / "data").string() + " --quiet --joints l_knee,neck_yaw --config ";
  const std::string tune = base + (dir / "small.toml").string() + " --out ";
  ASSERT_EQ(sh(tune + (dir / "out").string()), 0);
  for (const char* f : {"kalman.toml", "history.csv", "history.png", "summary.json"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto s = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_TRUE(s["joints"].contains("l_knee"));
  EXPECT_GT(s["joints"]["l_knee"]["fd_velocity_rmse"].get<double>(), 0);
  // the tuned file is a config every subcommand accepts
  {
    std::ifstream tuned(dir / "out" / "kalman.toml"), small(dir / "small.toml");
    std::ofstream(dir / "both.toml") << tuned.rdbuf() << "\n" << small.rdbuf();
  }
  EXPECT_EQ(sh(base + (dir / "both.toml").string() + " --out " + (dir / "out2").string()), 0);
  // bad input: exit 2, nothing written
  std::ofstream(dir / "bad.toml") << "[estimation.tuning]\ngenerationz = 5\n";
  EXPECT_EQ(WEXITSTATUS(sh(base + (dir / "bad.toml").string() + " --out " + (dir / "bad1").string())), 2);
  EXPECT_EQ(WEXITSTATUS(sh(bin + " tune-kf " + (dir / "nothing").string() + " --out " + (dir / "bad2").string())), 2);
  std::ofstream(dir / "data" / "joints.f32", std::ios::app) << "x";  // garbled: wrong size
  EXPECT_EQ(WEXITSTATUS(sh(tune + (dir / "bad3").string())), 2);
  for (const char* b : {"bad1", "bad2", "bad3"}) EXPECT_FALSE(fs::exists(dir / b)) << b;
  fs::remove_all(dir);
}
