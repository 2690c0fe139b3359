#pragma once
// The style classifier: multinomial logistic regression on z-scored gait features, L2-regularised, fitted by
// Newton's method (a few hundred parameters: the exact Hessian is cheap). Explainable: a weight per feature and
// style, on features in standard deviations.
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace stylewalk::style {

struct ClassifierParams {
  double l2 = 1.0;          // penalty (l2 / 2) |W|^2 on the feature weights (not the biases), against the summed loss
  int max_iterations = 50;  // Newton steps; it stops earlier when the step is below 1e-9
};

class StyleClassifier {
 public:
  // X: one sample per row; y: its class in [0, classes). Throws std::invalid_argument for no samples, a label
  // out of range or sizes that differ.
  static StyleClassifier fit(const Eigen::MatrixXd& X, const std::vector<int>& y, int classes,
                             const ClassifierParams& p = {});
  Eigen::VectorXd logProbabilities(const Eigen::VectorXd& x) const;  // per class
  int predict(const Eigen::VectorXd& x) const;
  // The fitted objective: summed negative log-likelihood plus the penalty (for tests of the optimum).
  double objective(const Eigen::MatrixXd& X, const std::vector<int>& y) const;
  int classes() const { return static_cast<int>(W_.rows()); }
  const Eigen::MatrixXd& weights() const { return W_; }  // classes x (features + 1), the bias last
  nlohmann::json toJson() const;                           // mean, scale, weights, l2

  // The same model with the weights replaced (tests probe the objective around the optimum).
  StyleClassifier withWeights(const Eigen::MatrixXd& W) const;

 private:
  Eigen::VectorXd standardised(const Eigen::VectorXd& x) const;
  Eigen::RowVectorXd mean_, scale_;
  Eigen::MatrixXd W_;
  double l2_ = 0;
};

// Grouped k-fold cross-validation: every group (a clip and its mirror) is held out once, in fold
// (its index among its class's groups) mod `folds`, so that each fold holds every class. Returns, per sample, the
// log-probabilities of the classifier trained without the sample's fold (rows = samples).
Eigen::MatrixXd crossValidated(const Eigen::MatrixXd& X, const std::vector<int>& y, const std::vector<int>& group,
                               int classes, int folds, const ClassifierParams& p = {});

}  // namespace stylewalk::style
