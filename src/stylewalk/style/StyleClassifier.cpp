#include "stylewalk/style/StyleClassifier.hpp"

#include <map>
#include <stdexcept>

namespace stylewalk::style {

namespace {

Eigen::VectorXd logSoftmax(const Eigen::VectorXd& z) {
  const double m = z.maxCoeff();
  return z.array() - (m + std::log((z.array() - m).exp().sum()));
}

}  // namespace

Eigen::VectorXd StyleClassifier::standardised(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(x.size() + 1);
  u.head(x.size()) = (x.transpose() - mean_).cwiseQuotient(scale_).transpose();
  u[x.size()] = 1.0;
  return u;
}

Eigen::VectorXd StyleClassifier::logProbabilities(const Eigen::VectorXd& x) const {
  return logSoftmax(W_ * standardised(x));
}

int StyleClassifier::predict(const Eigen::VectorXd& x) const {
  Eigen::Index best = 0;
  logProbabilities(x).maxCoeff(&best);
  return static_cast<int>(best);
}

double StyleClassifier::objective(const Eigen::MatrixXd& X, const std::vector<int>& y) const {
  double f = 0.5 * l2_ * W_.leftCols(W_.cols() - 1).squaredNorm();
  for (long i = 0; i < X.rows(); ++i) f -= logProbabilities(X.row(i).transpose())[y[i]];
  return f;
}

StyleClassifier StyleClassifier::withWeights(const Eigen::MatrixXd& W) const {
  StyleClassifier c = *this;
  c.W_ = W;
  return c;
}

StyleClassifier StyleClassifier::fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int classes,
                                     const ClassifierParams& p) {
  if (X.rows() == 0 || static_cast<long>(y.size()) != X.rows() || classes < 2)
    throw std::invalid_argument("StyleClassifier: no samples, fewer than two classes or labels of another size");
  for (int c : y)
    if (c < 0 || c >= classes) throw std::invalid_argument("StyleClassifier: a label out of range");
  StyleClassifier m;
  m.l2_ = p.l2;
  m.mean_ = X.colwise().mean();
  m.scale_ = ((X.rowwise() - m.mean_).colwise().squaredNorm() / static_cast<double>(X.rows())).cwiseSqrt();
  m.scale_ = m.scale_.unaryExpr([](double s) { return s > 1e-12 ? s : 1.0; });  // a constant feature stays 0
  const long d = X.cols() + 1, k = classes, n = k * d;
  m.W_ = Eigen::MatrixXd::Zero(k, d);
  Eigen::MatrixXd U(X.rows(), d);
  for (long i = 0; i < X.rows(); ++i) U.row(i) = m.standardised(X.row(i).transpose()).transpose();
  // The parameters stacked class by class: w = [W.row(0), W.row(1), ...]; the bias gets a tiny ridge so that the
  // Hessian stays definite (softmax is invariant to a common shift of the biases).
  Eigen::VectorXd ridge = Eigen::VectorXd::Constant(n, p.l2);
  for (long c = 0; c < k; ++c) ridge[c * d + d - 1] = 1e-8;
  for (int it = 0; it < p.max_iterations; ++it) {
    Eigen::VectorXd g = ridge.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(m.W_.transpose()).data(), n));
    Eigen::MatrixXd H = ridge.asDiagonal();
    for (long i = 0; i < U.rows(); ++i) {
      const Eigen::VectorXd prob = logSoftmax(m.W_ * U.row(i).transpose()).array().exp();
      Eigen::VectorXd r = prob;
      r[y[i]] -= 1.0;
      const Eigen::MatrixXd uu = U.row(i).transpose() * U.row(i);
      for (long a = 0; a < k; ++a) {
        g.segment(a * d, d) += r[a] * U.row(i).transpose();
        for (long b = 0; b < k; ++b) H.block(a * d, b * d, d, d) += ((a == b ? prob[a] : 0.0) - prob[a] * prob[b]) * uu;
      }
    }
    const Eigen::VectorXd step = H.ldlt().solve(g);
    // Newton with backtracking: the full step from far away can overshoot on separable data.
    const double f0 = m.objective(X, y);
    double t = 1.0;
    StyleClassifier next = m;
    for (; t > 1e-6; t *= 0.5) {
      Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(Eigen::MatrixXd(m.W_.transpose()).data(), n) - t * step;
      next.W_ = Eigen::Map<const Eigen::MatrixXd>(w.data(), d, k).transpose();
      if (next.objective(X, y) <= f0) break;
    }
    m = next;
    if (t * step.norm() < 1e-9) break;
  }
  return m;
}

nlohmann::json StyleClassifier::toJson() const {
  nlohmann::json w = nlohmann::json::array();
  for (long c = 0; c < W_.rows(); ++c) {
    std::vector<double> row(static_cast<size_t>(W_.cols()));
    for (long j = 0; j < W_.cols(); ++j) row[static_cast<size_t>(j)] = W_(c, j);
    w.push_back(row);
  }
  return {{"l2", l2_},
          {"mean", std::vector<double>(mean_.data(), mean_.data() + mean_.size())},
          {"scale", std::vector<double>(scale_.data(), scale_.data() + scale_.size())},
          {"weights", w}};
}

Eigen::MatrixXd crossValidated(const Eigen::MatrixXd& X, const std::vector<int>& y, const std::vector<int>& group,
                               int classes, int folds, const ClassifierParams& p) {
  std::map<int, int> fold_of;              // group -> fold
  std::map<int, int> groups_in_class;      // class -> groups seen so far
  for (size_t i = 0; i < y.size(); ++i)
    if (!fold_of.count(group[i])) fold_of[group[i]] = groups_in_class[y[i]]++ % folds;
  Eigen::MatrixXd out(X.rows(), classes);
  for (int f = 0; f < folds; ++f) {
    std::vector<long> train, test;
    for (long i = 0; i < X.rows(); ++i) (fold_of[group[i]] == f ? test : train).push_back(i);
    if (test.empty()) continue;
    Eigen::MatrixXd Xt(static_cast<long>(train.size()), X.cols());
    std::vector<int> yt;
    for (size_t r = 0; r < train.size(); ++r) Xt.row(static_cast<long>(r)) = X.row(train[r]), yt.push_back(y[train[r]]);
    const auto c = StyleClassifier::fit(Xt, yt, classes, p);
    for (long i : test) out.row(i) = c.logProbabilities(X.row(i).transpose()).transpose();
  }
  return out;
}

}  // namespace stylewalk::style
