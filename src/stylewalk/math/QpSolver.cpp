#include "stylewalk/math/QpSolver.hpp"

#include <cmath>
#include <limits>

namespace stylewalk::math {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFeasTol = 1e-9;   // constraint violation accepted at the optimum (scaled by |c| + 1)
constexpr double kDepTol = 1e-12;   // relative size of a normal's component outside the active span

void givens(double a, double b, double& c, double& s, double& h) {
  h = std::hypot(a, b);
  if (h == 0) {
    c = 1, s = 0;
  } else {
    c = a / h, s = b / h;
  }
}
}  // namespace

QpProblem::QpProblem(int n, int n_eq, int n_ineq)
    : H(Eigen::MatrixXd::Identity(n, n)),
      g(Eigen::VectorXd::Zero(n)),
      A(Eigen::MatrixXd::Zero(n_eq, n)),
      b(Eigen::VectorXd::Zero(n_eq)),
      C(Eigen::MatrixXd::Zero(n_ineq, n)),
      d(Eigen::VectorXd::Zero(n_ineq)),
      lower(Eigen::VectorXd::Constant(n, -kInf)),
      upper(Eigen::VectorXd::Constant(n, kInf)) {}

QpSolver::QpSolver(int n, int n_eq, int n_ineq)
    : n_(n), n_eq_(n_eq), n_ineq_(n_ineq), llt_(n), J_(n, n), R_(n, n), x_(n), d_(n), z_(n), r_(n), u_(n) {
  active_.reserve(n);
  warm_.reserve(n);
  is_active_.assign(n_eq + n_ineq + 2 * n, 0);
}

double QpSolver::normalDot(const QpProblem& p, int k, const Eigen::VectorXd& v) const {
  if (k < n_eq_) return p.A.row(k).dot(v);
  k -= n_eq_;
  if (k < n_ineq_) return -p.C.row(k).dot(v);
  k -= n_ineq_;
  return k < n_ ? v[k] : -v[k - n_];
}

double QpSolver::rhs(const QpProblem& p, int k) const {
  if (k < n_eq_) return p.b[k];
  k -= n_eq_;
  if (k < n_ineq_) return -p.d[k];
  k -= n_ineq_;
  return k < n_ ? p.lower[k] : -p.upper[k - n_];
}

void QpSolver::computeJtN(const QpProblem& p, int k) {
  if (k < n_eq_) {
    d_.noalias() = J_.transpose() * p.A.row(k).transpose();
  } else if (k < n_eq_ + n_ineq_) {
    d_.noalias() = -J_.transpose() * p.C.row(k - n_eq_).transpose();
  } else {
    const int j = k - n_eq_ - n_ineq_;
    if (j < n_) {
      d_ = J_.row(j).transpose();
    } else {
      d_ = -J_.row(j - n_).transpose();
    }
  }
}

void QpSolver::computeSteps() {
  z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
  r_.head(q_) = d_.head(q_);
  R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
}

bool QpSolver::addConstraint() {
  // Rotate d_ (and J's columns) so that only its first q+1 entries are non-zero.
  for (int j = n_ - 1; j > q_; --j) {
    double c, s, h;
    givens(d_[j - 1], d_[j], c, s, h);
    if (s == 0) continue;
    d_[j - 1] = h, d_[j] = 0;
    for (int i = 0; i < n_; ++i) {
      const double a = J_(i, j - 1), b = J_(i, j);
      J_(i, j - 1) = c * a + s * b;
      J_(i, j) = -s * a + c * b;
    }
  }
  if (std::abs(d_[q_]) <= kDepTol * std::max(1.0, d_.norm())) return false;
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  ++q_;
  return true;
}

void QpSolver::dropConstraint(int pos) {
  is_active_[active_[pos]] = 0;
  for (int k = pos; k < q_ - 1; ++k) {
    active_[k] = active_[k + 1];
    u_[k] = u_[k + 1];
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
  }
  active_.pop_back();
  --q_;
  // R is now upper Hessenberg from column pos on: restore the triangle with rotations of rows k, k+1.
  for (int k = pos; k < q_; ++k) {
    double c, s, h;
    givens(R_(k, k), R_(k + 1, k), c, s, h);
    if (s == 0) continue;
    R_(k, k) = h, R_(k + 1, k) = 0;
    for (int col = k + 1; col < q_; ++col) {
      const double a = R_(k, col), b = R_(k + 1, col);
      R_(k, col) = c * a + s * b;
      R_(k + 1, col) = -s * a + c * b;
    }
    for (int i = 0; i < n_; ++i) {
      const double a = J_(i, k), b = J_(i, k + 1);
      J_(i, k) = c * a + s * b;
      J_(i, k + 1) = -s * a + c * b;
    }
  }
}

int QpSolver::selectViolated(const QpProblem& p) const {
  int best = -1;
  double best_v = 0;
  auto consider = [&](int k) {
    if (is_active_[k]) return;
    const double c = rhs(p, k);
    if (!std::isfinite(c)) return;
    const double v = normalDot(p, k, x_) - c;  // >= 0 when satisfied
    if (v < -kFeasTol * (1 + std::abs(c)) && v < best_v) best = k, best_v = v;
  };
  for (int k : warm_) consider(k);
  if (best >= 0) return best;
  for (int k = n_eq_, total = n_eq_ + n_ineq_ + 2 * n_; k < total; ++k) consider(k);
  return best;
}

QpStatus QpSolver::solve(const QpProblem& p) {
  iterations_ = 0;
  if (!p.H.allFinite() || !p.g.allFinite() || !p.A.allFinite() || !p.b.allFinite() || !p.C.allFinite() ||
      !p.d.allFinite() || p.lower.hasNaN() || p.upper.hasNaN()) {
    return QpStatus::InvalidInput;
  }
  for (int j = 0; j < n_; ++j)
    if (p.lower[j] > p.upper[j]) return QpStatus::Infeasible;
  llt_.compute(p.H);
  if (llt_.info() != Eigen::Success) return QpStatus::NotConvex;
  // J = L^-T, x = unconstrained minimiser.
  J_.setIdentity();
  llt_.matrixU().solveInPlace(J_);
  x_ = -p.g;
  llt_.solveInPlace(x_);
  q_ = 0;
  active_.clear();
  std::fill(is_active_.begin(), is_active_.end(), 0);

  for (int k = 0; k < n_eq_; ++k) {
    computeJtN(p, k);
    computeSteps();
    const double viol = p.b[k] - normalDot(p, k, x_);
    const double zn = normalDot(p, k, z_);
    if (z_.norm() <= kDepTol * std::max(1.0, d_.norm()) || std::abs(zn) < 1e-14) {
      // the row is a combination of rows already active: redundant if consistent, otherwise infeasible
      if (std::abs(viol) > 1e-8 * (1 + std::abs(p.b[k]))) return QpStatus::Infeasible;
      continue;
    }
    const double t = viol / zn;
    x_ += t * z_;
    u_.head(q_) -= t * r_.head(q_);
    u_[q_] = t;
    if (!addConstraint()) return QpStatus::Infeasible;
    active_.push_back(k);
    is_active_[k] = 1;
  }

  while (true) {
    const int k = selectViolated(p);
    if (k < 0) break;
    double u_plus = 0;
    while (true) {
      if (++iterations_ > max_iter_) return QpStatus::IterationLimit;
      computeJtN(p, k);
      computeSteps();
      // largest dual step keeping the inequality multipliers non-negative
      double t1 = kInf;
      int drop = -1;
      for (int i = 0; i < q_; ++i) {
        if (active_[i] < n_eq_ || r_[i] <= 0) continue;
        const double ratio = u_[i] / r_[i];
        if (ratio < t1) t1 = ratio, drop = i;
      }
      const double s = normalDot(p, k, x_) - rhs(p, k);
      const double zn = normalDot(p, k, z_);
      const bool primal = z_.norm() > kDepTol * std::max(1.0, d_.norm()) && zn > 1e-14;
      const double t2 = primal ? -s / zn : kInf;
      const double t = std::min(t1, t2);
      if (!std::isfinite(t)) return QpStatus::Infeasible;
      if (primal) x_ += t * z_;
      u_.head(q_) -= t * r_.head(q_);
      u_plus += t;
      if (primal && t2 <= t1) {
        if (!addConstraint()) return QpStatus::Infeasible;
        u_[q_ - 1] = u_plus;
        active_.push_back(k);
        is_active_[k] = 1;
        break;
      }
      dropConstraint(drop);
    }
  }

  warm_.clear();
  for (int i = 0; i < q_; ++i)
    if (active_[i] >= n_eq_) warm_.push_back(active_[i]);
  z_.noalias() = p.H * x_;
  f_ = 0.5 * x_.dot(z_) + p.g.dot(x_);
  return x_.allFinite() ? QpStatus::Optimal : QpStatus::InvalidInput;
}

}  // namespace stylewalk::math
