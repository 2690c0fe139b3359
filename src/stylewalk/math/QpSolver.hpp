#pragma once
// Dense strictly convex QP solver (Goldfarb-Idnani dual active set):
//   min 1/2 x'Hx + g'x   s.t.   A x = b,   C x <= d,   lower <= x <= upper   (bounds may be +-inf).
// The solver keeps the previous active set and, on the next solve, adds the constraints of that set first
// when they are violated (warm start); any order keeps the method exact, this one saves iterations when the
// problem changes little between calls (the 500 Hz IK). All memory is allocated at construction.
#include <Eigen/Dense>
#include <vector>

namespace stylewalk::math {

enum class QpStatus { Optimal, Infeasible, NotConvex, IterationLimit, InvalidInput };

struct QpProblem {
  QpProblem(int n, int n_eq, int n_ineq);
  Eigen::MatrixXd H;                 // n x n, symmetric positive definite
  Eigen::VectorXd g;                 // n
  Eigen::MatrixXd A;                 // n_eq x n
  Eigen::VectorXd b;                 // n_eq
  Eigen::MatrixXd C;                 // n_ineq x n
  Eigen::VectorXd d;                 // n_ineq
  Eigen::VectorXd lower, upper;      // n, +-infinity for none
};

class QpSolver {
 public:
  QpSolver(int n, int n_eq, int n_ineq);

  // Solves p (dimensions as at construction). The solution is valid only when Optimal is returned.
  QpStatus solve(const QpProblem& p);
  const Eigen::VectorXd& solution() const { return x_; }
  double objective() const { return f_; }
  int iterations() const { return iterations_; }
  int activeCount() const { return q_; }
  void resetWarmStart() { warm_.clear(); }
  void setMaxIterations(int n) { max_iter_ = n; }

 private:
  // Constraint k in the form n_k' x >= c_k: k < n_eq: equality rows of A; then n_ineq rows of -C;
  // then lower bounds, then upper bounds (normals +-e_j).
  double normalDot(const QpProblem& p, int k, const Eigen::VectorXd& v) const;
  double rhs(const QpProblem& p, int k) const;
  void computeJtN(const QpProblem& p, int k);  // d_ = J' n_k
  void computeSteps();                         // z_ = J2 d2, r_ = R^-1 d1
  bool addConstraint();                        // uses d_; false when n_k depends on the active normals
  void dropConstraint(int pos);
  int selectViolated(const QpProblem& p) const;  // most violated inactive inequality, -1 if none

  int n_, n_eq_, n_ineq_, max_iter_ = 1000;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd J_, R_;
  Eigen::VectorXd x_, d_, z_, r_, u_;
  std::vector<int> active_;  // constraint ids, size q_
  std::vector<int> warm_;    // inequality ids active at the previous optimum
  std::vector<char> is_active_;
  int q_ = 0, iterations_ = 0;
  double f_ = 0;
};

}  // namespace stylewalk::math
