// math::SparseLdlt against Eigen's dense solvers (the independent reference): solutions, inertia and singularity
// of random sparse KKT matrices [H A'; A -delta I], whose constraint rows have zero diagonals.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Dense>

#include "stylewalk/math/SparseLdlt.hpp"

using stylewalk::math::SparseLdlt;

namespace {

struct Triplets {
  int n = 0;
  std::vector<int> rows, cols;
  std::vector<double> values;
  void add(int r, int c, double v) { rows.push_back(r), cols.push_back(c), values.push_back(v); }
  Eigen::MatrixXd dense() const {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (size_t k = 0; k < rows.size(); ++k) {
      A(rows[k], cols[k]) += values[k];
      if (rows[k] != cols[k]) A(cols[k], rows[k]) += values[k];
    }
    return A;
  }
};

// A banded chain of `stages` blocks like the NMPC's: per stage a sparse H block (some zero diagonals: variables
// without curvature) and constraint rows coupling it to the next stage. `rank_deficient`: one constraint row
// repeated. Upper and lower triangle entries mixed, some entries split into duplicates.
Triplets kkt(int stages, unsigned seed, double delta, bool rank_deficient = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int nv = 6, nc = 3, nx = stages * nv, m = (stages - 1) * nc + (rank_deficient ? 1 : 0);
  Triplets t;
  t.n = nx + m;
  for (int s = 0; s < stages; ++s) {
    for (int i = 0; i < nv; ++i) {
      const int r = s * nv + i;
      if (i % 3) t.add(r, r, 1 + 5 * std::abs(u(rng)));  // every third variable without curvature
      for (int j = 0; j < i; ++j)
        if (rng() % 3 == 0) t.add(rng() % 2 ? r : s * nv + j, rng() % 2 ? s * nv + j : r, 0.3 * u(rng));
    }
  }
  for (int s = 0; s + 1 < stages; ++s)
    for (int c = 0; c < nc; ++c) {
      const int row = nx + s * nc + c;
      for (int j = 0; j < 2 * nv; ++j)
        if (rng() % 2 == 0 || j % nv == c || j % nv == c + 3) {  // each variable without curvature constrained
          const double a = u(rng);
          t.add(row, s * nv + j, a / 2), t.add(s * nv + j, row, a / 2);  // a duplicate, across the triangles
        }
      if (delta > 0) t.add(row, row, -delta);
    }
  if (rank_deficient) {  // the last row again: a dependent constraint
    const int last = nx + m - 2, copy = nx + m - 1;
    for (size_t k = 0, e = t.rows.size(); k < e; ++k)
      if (t.rows[k] == last && t.cols[k] < nx) t.add(copy, t.cols[k], t.values[k]);
      else if (t.cols[k] == last && t.rows[k] < nx) t.add(t.rows[k], copy, t.values[k]);
  }
  return t;
}

int negativeEigenvalues(const Eigen::MatrixXd& A) {
  return static_cast<int>((Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues().array() < 0).count());
}

}  // namespace

TEST(SparseLdlt, SolvesKktSystemsLikeADenseSolverWithTheirInertia) {
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Triplets t = kkt(12, seed, seed % 2 ? 0.0 : 1e-9);
    SparseLdlt ldlt;
    ldlt.analyse(t.n, t.rows, t.cols, t.values);
    const auto f = ldlt.factorize(t.values);
    const Eigen::MatrixXd A = t.dense();
    ASSERT_FALSE(f.singular) << seed;
    EXPECT_EQ(f.negative_pivots, negativeEigenvalues(A)) << seed;
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(t.n, -1, 2);
    Eigen::VectorXd x = b;
    ldlt.solve({x.data(), static_cast<size_t>(x.size())});
    // 1x1 pivots in a fixed order can grow (pivots down to 1e-13 of their row pass the analysis): accurate to
    // 1e-6 as it stands, to round-off after one step of iterative refinement, as Ipopt does
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-6) << seed;
    Eigen::VectorXd r = b - A * x;
    ldlt.solve({r.data(), static_cast<size_t>(r.size())});
    x += r;
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-12) << seed;
    const Eigen::VectorXd reference = A.fullPivLu().solve(b);
    EXPECT_LT((x - reference).norm() / reference.norm(), 1e-10) << seed;
  }
}

TEST(SparseLdlt, KeepsItsOrderingForNewValuesAndRefactorises) {
  const Triplets a = kkt(10, 7, 0.0);
  Triplets b = a;
  for (size_t k = 0; k < b.values.size(); ++k)
    if (b.rows[k] == b.cols[k]) b.values[k] *= 3;  // other values, the same pattern
  SparseLdlt ldlt;
  ldlt.analyse(a.n, a.rows, a.cols, a.values);
  ASSERT_FALSE(ldlt.factorize(b.values).singular);
  Eigen::VectorXd x = Eigen::VectorXd::Ones(b.n);
  ldlt.solve({x.data(), static_cast<size_t>(x.size())});
  EXPECT_LT((b.dense() * x - Eigen::VectorXd::Ones(b.n)).norm(), 1e-9);
}

TEST(SparseLdlt, ReportsADependentConstraintAsSingular) {
  const Triplets t = kkt(8, 3, 0.0, true);
  SparseLdlt ldlt;
  ldlt.analyse(t.n, t.rows, t.cols, t.values);
  EXPECT_TRUE(ldlt.factorize(t.values).singular);
  Triplets regularised = t;  // what Ipopt does next: -delta_c on the constraint rows
  for (int r = t.n - 22; r < t.n; ++r) regularised.add(r, r, -1e-8);
  SparseLdlt again;
  again.analyse(regularised.n, regularised.rows, regularised.cols, regularised.values);
  EXPECT_FALSE(again.factorize(regularised.values).singular);
}

TEST(SparseLdlt, RejectsBadInput) {
  SparseLdlt ldlt;
  const std::vector<int> r = {0, 5}, c = {0, 0};
  const std::vector<double> v = {1, 1};
  EXPECT_THROW(ldlt.analyse(3, r, c, v), std::invalid_argument);  // row 5 of a 3 x 3 matrix
  EXPECT_THROW(ldlt.analyse(3, r, c, std::vector<double>{1}), std::invalid_argument);
  ldlt.analyse(6, r, c, v);
  EXPECT_THROW(ldlt.factorize(std::vector<double>{1}), std::invalid_argument);
}
