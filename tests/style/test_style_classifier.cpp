#include <gtest/gtest.h>

#include <random>

#include "stylewalk/style/StyleClassifier.hpp"

namespace style = stylewalk::style;

namespace {

// `per_class` samples of each of `classes` unit Gaussian blobs in `dims` dimensions, their centres drawn with
// standard deviation `spread` (from `centre_seed`), the samples from `seed`.
void blobs(int classes, int per_class, int dims, double spread, unsigned seed, Eigen::MatrixXd& X, std::vector<int>& y,
           unsigned centre_seed = 0) {
  std::mt19937 rng(seed), crng(centre_seed);
  std::normal_distribution<double> n(0, 1);
  Eigen::MatrixXd centres(classes, dims);
  for (long i = 0; i < centres.size(); ++i) centres.data()[i] = spread * n(crng);
  X.resize(classes * per_class, dims);
  y.clear();
  for (int c = 0; c < classes; ++c)
    for (int i = 0; i < per_class; ++i) {
      const long r = c * per_class + i;
      for (int d = 0; d < dims; ++d) X(r, d) = centres(c, d) + n(rng);
      y.push_back(c);
    }
}

double accuracy(const style::StyleClassifier& c, const Eigen::MatrixXd& X, const std::vector<int>& y) {
  int right = 0;
  for (long i = 0; i < X.rows(); ++i) right += c.predict(X.row(i).transpose()) == y[i];
  return static_cast<double>(right) / X.rows();
}

// The share of rows whose most probable class is the label.
double heldOutAccuracy(const Eigen::MatrixXd& log_prob, const std::vector<int>& y) {
  int right = 0;
  for (long i = 0; i < log_prob.rows(); ++i) {
    Eigen::Index best;
    log_prob.row(i).maxCoeff(&best);
    right += best == y[i];
  }
  return static_cast<double>(right) / log_prob.rows();
}

}  // namespace

TEST(StyleClassifier, SeparatesSeparableClassesOnNewSamples) {
  Eigen::MatrixXd X, Xt;
  std::vector<int> y, yt;
  blobs(7, 40, 10, 4.0, 1, X, y);
  blobs(7, 40, 10, 4.0, 2, Xt, yt);  // the same centres, new samples
  const auto c = style::StyleClassifier::fit(X, y, 7);
  EXPECT_EQ(c.classes(), 7);
  EXPECT_GT(accuracy(c, Xt, yt), 0.97);
  const auto p = c.logProbabilities(X.row(0).transpose());
  EXPECT_NEAR(p.array().exp().sum(), 1.0, 1e-9);
}

// The fit is the objective's minimum: no single weight moved either way lowers it (an independent check of the
// Newton steps: the objective is evaluated directly).
TEST(StyleClassifier, TheFitIsTheObjectivesMinimum) {
  Eigen::MatrixXd X;
  std::vector<int> y;
  blobs(3, 30, 4, 1.0, 7, X, y);  // overlapping: a finite optimum even without the penalty
  for (double l2 : {0.1, 1.0, 10.0}) {
    const auto c = style::StyleClassifier::fit(X, y, 3, {l2, 100});
    const double f = c.objective(X, y);
    for (long i = 0; i < c.weights().size(); ++i)
      for (double h : {-1e-4, 1e-4}) {
        Eigen::MatrixXd W = c.weights();
        W.data()[i] += h;
        EXPECT_GE(c.withWeights(W).objective(X, y), f - 1e-9) << "l2 " << l2 << " weight " << i;
      }
  }
  // A stronger penalty gives smaller weights.
  const auto loose = style::StyleClassifier::fit(X, y, 3, {0.01, 100}), tight = style::StyleClassifier::fit(X, y, 3, {100, 100});
  EXPECT_LT(tight.weights().leftCols(4).norm(), 0.5 * loose.weights().leftCols(4).norm());
}

// Held-out by group: samples of a group are never predicted by a model that saw the group. Here the label is a
// property of the group alone (random features, each group's own offset): resubstitution learns the groups,
// the grouped cross-validation is near chance.
TEST(StyleClassifier, CrossValidationHoldsOutWholeGroups) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  const int groups = 40, per_group = 10;
  Eigen::MatrixXd X(groups * per_group, 6);
  std::vector<int> y, group;
  for (int g = 0; g < groups; ++g) {
    Eigen::VectorXd offset(6);
    for (int d = 0; d < 6; ++d) offset[d] = 3 * n(rng);
    for (int i = 0; i < per_group; ++i) {
      for (int d = 0; d < 6; ++d) X(g * per_group + i, d) = offset[d] + 0.1 * n(rng);
      y.push_back(g % 2), group.push_back(g);
    }
  }
  EXPECT_LT(heldOutAccuracy(style::crossValidated(X, y, group, 2, 5, {0.01, 100}), y), 0.75);
  // and on data whose label the features carry, the held-out accuracy is high
  Eigen::MatrixXd B;
  std::vector<int> yb, gb;
  blobs(4, 50, 5, 4.0, 5, B, yb);
  for (size_t i = 0; i < yb.size(); ++i) gb.push_back(static_cast<int>(i / 5));
  EXPECT_GT(heldOutAccuracy(style::crossValidated(B, yb, gb, 4, 5), yb), 0.95);
}

TEST(StyleClassifier, BadInputIsRefused) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(4, 2);
  EXPECT_THROW(style::StyleClassifier::fit(X, {0, 1, 2}, 2), std::invalid_argument);        // sizes differ
  EXPECT_THROW(style::StyleClassifier::fit(X, {0, 1, 2, 3}, 3), std::invalid_argument);     // label out of range
  EXPECT_THROW(style::StyleClassifier::fit(Eigen::MatrixXd(0, 2), {}, 2), std::invalid_argument);
}
