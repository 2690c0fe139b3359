// The dense QP solver against Ipopt as an independent oracle, plus degenerate and infeasible cases.
#include <gtest/gtest.h>

#include <random>

#include "IpoptQp.hpp"
#include "stylewalk/math/QpSolver.hpp"

using stylewalk::math::QpProblem;
using stylewalk::math::QpSolver;
using stylewalk::math::QpStatus;

namespace {

constexpr int kN = 32, kEq = 15, kIneq = 4;

// A random feasible QP of the IK's size: 15 equalities, 4 general inequalities, box bounds on 26 variables;
// the gradient is large enough that several inequalities are active at the optimum.
QpProblem randomQp(std::mt19937& rng, int n_eq = kEq) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  auto rnd = [&](int r, int c) { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); })); };
  QpProblem p(kN, n_eq, kIneq);
  const Eigen::MatrixXd M = rnd(kN + 8, kN);
  p.H = M.transpose() * M + 0.01 * Eigen::MatrixXd::Identity(kN, kN);
  p.g = 10 * rnd(kN, 1);
  p.A = rnd(n_eq, kN);
  const Eigen::VectorXd x0 = 0.5 * (Eigen::VectorXd::NullaryExpr(kN, [&] { return 2 * U(rng) - 1; }));
  p.b = p.A * x0;
  p.C = rnd(kIneq, kN);
  p.d = p.C * x0 + Eigen::VectorXd::NullaryExpr(kIneq, [&] { return 0.5 * U(rng); });
  p.lower.tail(26).setConstant(-1.0);
  p.upper.tail(26).setConstant(1.0);
  return p;
}

void expectSameAsIpopt(const QpProblem& p, QpSolver& s, const std::string& what) {
  ASSERT_EQ(s.solve(p), QpStatus::Optimal) << what;
  const auto ref = stylewalk::test::solveWithIpopt(p);
  ASSERT_TRUE(ref.solved) << what;
  EXPECT_LT((s.solution() - ref.x).lpNorm<Eigen::Infinity>(), 1e-6) << what;
  EXPECT_NEAR(s.objective(), ref.objective, 1e-6 * (1 + std::abs(ref.objective))) << what;
}

}  // namespace

TEST(QpSolver, MatchesIpoptOnAThousandRandomIkSizedQps) {
  std::mt19937 rng(7);
  QpSolver s(kN, kEq, kIneq);
  int with_active = 0;
  for (int i = 0; i < 1000; ++i) {
    const QpProblem p = randomQp(rng);
    expectSameAsIpopt(p, s, "qp " + std::to_string(i));
    with_active += s.activeCount() > kEq;
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(with_active, 900);  // the set exercises the inequality machinery, not just the equalities
}

TEST(QpSolver, SolutionSatisfiesTheConstraints) {
  std::mt19937 rng(3);
  QpSolver s(kN, kEq, kIneq);
  const QpProblem p = randomQp(rng);
  ASSERT_EQ(s.solve(p), QpStatus::Optimal);
  const Eigen::VectorXd& x = s.solution();
  EXPECT_LT((p.A * x - p.b).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_LT((p.C * x - p.d).maxCoeff(), 1e-9);
  EXPECT_LT((x - p.upper).maxCoeff(), 1e-9);
  EXPECT_LT((p.lower - x).maxCoeff(), 1e-9);
}

TEST(QpSolver, WarmStartGivesTheSameOptimumInNoMoreIterations) {
  std::mt19937 rng(11);
  QpProblem p = randomQp(rng);
  QpSolver warm(kN, kEq, kIneq), cold(kN, kEq, kIneq);
  ASSERT_EQ(warm.solve(p), QpStatus::Optimal);
  int warm_iters = 0, cold_iters = 0;
  for (int k = 0; k < 20; ++k) {
    p.g += 0.05 * Eigen::VectorXd::Ones(kN);  // a slowly changing problem, as in the 500 Hz loop
    ASSERT_EQ(warm.solve(p), QpStatus::Optimal);
    cold.resetWarmStart();
    ASSERT_EQ(cold.solve(p), QpStatus::Optimal);
    EXPECT_LT((warm.solution() - cold.solution()).lpNorm<Eigen::Infinity>(), 1e-9);
    warm_iters += warm.iterations();
    cold_iters += cold.iterations();
  }
  EXPECT_LE(warm_iters, cold_iters);
}

TEST(QpSolver, RedundantEqualitiesAreAccepted) {
  std::mt19937 rng(5);
  QpProblem p = randomQp(rng, kEq - 1);
  QpProblem dup(kN, kEq, kIneq);
  dup = p;  // copy, then replace the equality block with one duplicated (rank-deficient) row
  dup.A.resize(kEq, kN);
  dup.b.resize(kEq);
  dup.A.topRows(kEq - 1) = p.A;
  dup.b.head(kEq - 1) = p.b;
  dup.A.row(kEq - 1) = 2.0 * p.A.row(3);
  dup.b[kEq - 1] = 2.0 * p.b[3];
  QpSolver s1(kN, kEq - 1, kIneq), s2(kN, kEq, kIneq);
  ASSERT_EQ(s1.solve(p), QpStatus::Optimal);
  ASSERT_EQ(s2.solve(dup), QpStatus::Optimal);
  EXPECT_LT((s1.solution() - s2.solution()).lpNorm<Eigen::Infinity>(), 1e-8);
  expectSameAsIpopt(dup, s2, "rank-deficient equalities");
}

TEST(QpSolver, DegenerateVertexWithRedundantActiveInequalities) {
  // min |x - (2,2)|^2 s.t. x1 <= 1, x2 <= 1, x1 + x2 <= 2, 2 x1 + 2 x2 <= 4: four constraints active at (1,1).
  QpProblem p(2, 0, 2);
  p.H = 2 * Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::Vector2d(-4, -4);
  p.C << 1, 1, 2, 2;
  p.d << 2, 4;
  p.upper << 1, 1;
  QpSolver s(2, 0, 2);
  ASSERT_EQ(s.solve(p), QpStatus::Optimal);
  EXPECT_LT((s.solution() - Eigen::Vector2d(1, 1)).norm(), 1e-12);
  const auto ref = stylewalk::test::solveWithIpopt(p);
  EXPECT_LT((s.solution() - ref.x).norm(), 1e-6);
}

TEST(QpSolver, InfeasibleProblemsAreReported) {
  std::mt19937 rng(9);
  QpSolver s(kN, kEq, kIneq);
  QpProblem p = randomQp(rng);
  p.A.row(1) = p.A.row(0);
  p.b[1] = p.b[0] + 1.0;  // inconsistent equalities
  EXPECT_EQ(s.solve(p), QpStatus::Infeasible);

  p = randomQp(rng);
  p.lower[10] = 2.0, p.upper[10] = 1.0;  // empty box
  EXPECT_EQ(s.solve(p), QpStatus::Infeasible);

  p = randomQp(rng);  // an equality that forces x_31 = 3 against the bound x_31 <= 1
  p.A.row(0).setZero();
  p.A(0, 31) = 1;
  p.b[0] = 3;
  EXPECT_EQ(s.solve(p), QpStatus::Infeasible);
  EXPECT_FALSE(stylewalk::test::solveWithIpopt(p).solved);  // the oracle agrees

  p = randomQp(rng);  // general inequalities that exclude each other
  p.C.row(1) = -p.C.row(0);
  p.d[1] = -p.d[0] - 1.0;
  EXPECT_EQ(s.solve(p), QpStatus::Infeasible);
}

TEST(QpSolver, BadInputIsReportedNotSolved) {
  std::mt19937 rng(1);
  QpSolver s(kN, kEq, kIneq);
  QpProblem p = randomQp(rng);
  p.H(0, 0) = -5;  // indefinite
  EXPECT_EQ(s.solve(p), QpStatus::NotConvex);
  p = randomQp(rng);
  p.g[3] = std::nan("");
  EXPECT_EQ(s.solve(p), QpStatus::InvalidInput);
  p = randomQp(rng);
  s.setMaxIterations(1);
  s.resetWarmStart();
  EXPECT_EQ(s.solve(p), QpStatus::IterationLimit);
}
