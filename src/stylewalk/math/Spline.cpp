#include "stylewalk/math/Spline.hpp"

#include <algorithm>
#include <stdexcept>

namespace stylewalk::math {

namespace {
// d-th derivative of the monomial basis t^k at tau: row of coefficients.
double basis(int k, int d, double tau) {
  if (d > k) return 0;
  double f = 1;
  for (int i = 0; i < d; ++i) f *= (k - i);
  double p = 1;
  for (int i = 0; i < k - d; ++i) p *= tau;
  return f * p;
}
}  // namespace

void Spline::build(SplineOrder order, const double* times, const double* positions, int count, SplineBoundary start,
                   SplineBoundary end) {
  if (count < 2 || count > kMaxKnots) throw std::invalid_argument("Spline: 2 to 4 knots");
  for (int i = 1; i < count; ++i)
    if (!(times[i] > times[i - 1])) throw std::invalid_argument("Spline: knot times must increase");
  degree_ = order == SplineOrder::MinJerk ? 5 : 3;
  segments_ = count - 1;
  const int nc = degree_ + 1, n = segments_ * nc;
  constexpr int kMax = (kMaxKnots - 1) * kMaxCoeffs;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax> M(n, n);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1> rhs(n);
  M.setZero();
  rhs.setZero();
  int row = 0;
  for (int s = 0; s < segments_; ++s) {
    const double h = times[s + 1] - times[s];
    for (int k = 0; k < nc; ++k) M(row, s * nc + k) = basis(k, 0, 0.0);
    rhs[row++] = positions[s];
    for (int k = 0; k < nc; ++k) M(row, s * nc + k) = basis(k, 0, h);
    rhs[row++] = positions[s + 1];
    if (s + 1 < segments_) {  // continuity of derivatives 1 .. degree-1 at the interior knot
      for (int d = 1; d < degree_; ++d, ++row) {
        for (int k = 0; k < nc; ++k) {
          M(row, s * nc + k) = basis(k, d, h);
          M(row, (s + 1) * nc + k) = -basis(k, d, 0.0);
        }
      }
    }
  }
  const int last = segments_ - 1;
  const double h_last = times[segments_] - times[last];
  const int boundary_derivs = degree_ == 5 ? 2 : 1;
  for (int d = 1; d <= boundary_derivs; ++d) {
    for (int k = 0; k < nc; ++k) M(row, k) = basis(k, d, 0.0);
    rhs[row++] = d == 1 ? start.velocity : start.acceleration;
    for (int k = 0; k < nc; ++k) M(row, last * nc + k) = basis(k, d, h_last);
    rhs[row++] = d == 1 ? end.velocity : end.acceleration;
  }
  const auto coeffs = M.partialPivLu().solve(rhs).eval();
  for (int s = 0; s < segments_; ++s)
    for (int k = 0; k < nc; ++k) c_[s][k] = coeffs[s * nc + k];
  for (int i = 0; i < count; ++i) t_[i] = times[i];
}

SplineSample Spline::evaluate(double t) const {
  t = std::clamp(t, t_[0], t_[segments_]);
  int s = 0;
  while (s + 1 < segments_ && t >= t_[s + 1]) ++s;
  const double tau = t - t_[s];
  SplineSample out;
  for (int k = 0; k <= degree_; ++k) {
    out.position += c_[s][k] * basis(k, 0, tau);
    out.velocity += c_[s][k] * basis(k, 1, tau);
    out.acceleration += c_[s][k] * basis(k, 2, tau);
  }
  return out;
}

}  // namespace stylewalk::math
