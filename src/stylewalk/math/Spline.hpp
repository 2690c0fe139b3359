#pragma once
// Scalar piecewise-polynomial interpolation through up to kMaxKnots knots:
//  * MinAcceleration: C2 cubic spline, boundary velocities imposed (the minimum-acceleration interpolant);
//  * MinJerk: C4 quintic spline, boundary velocities and accelerations imposed (the minimum-jerk interpolant).
// Fixed-size storage: building and evaluating never allocate.
#include <array>

#include <Eigen/Dense>

namespace stylewalk::math {

enum class SplineOrder { MinAcceleration, MinJerk };

struct SplineBoundary {
  double velocity = 0, acceleration = 0;  // acceleration is used by MinJerk only
};

struct SplineSample {
  double position = 0, velocity = 0, acceleration = 0;
};

class Spline {
 public:
  static constexpr int kMaxKnots = 4;

  // times strictly increasing; 2 <= count <= kMaxKnots. Throws std::invalid_argument otherwise.
  void build(SplineOrder order, const double* times, const double* positions, int count, SplineBoundary start,
             SplineBoundary end);
  // Clamped to [first, last] knot time.
  SplineSample evaluate(double t) const;
  double endTime() const { return t_[segments_]; }

 private:
  static constexpr int kMaxCoeffs = 6;
  int degree_ = 3, segments_ = 0;
  std::array<double, kMaxKnots> t_{};
  std::array<std::array<double, kMaxCoeffs>, kMaxKnots - 1> c_{};  // per segment, in powers of (t - t_i)
};

}  // namespace stylewalk::math
