#include <gtest/gtest.h>

#include "stylewalk/math/Spline.hpp"

using stylewalk::math::Spline;
using stylewalk::math::SplineOrder;

TEST(Spline, InterpolatesKnotsWithTheBoundaryConditions) {
  for (auto order : {SplineOrder::MinAcceleration, SplineOrder::MinJerk}) {
    Spline s;
    const double t[3] = {0.0, 0.3, 1.0}, p[3] = {0.0, 0.05, 0.02};
    s.build(order, t, p, 3, {0.1, 0.2}, {0.0, 0.0});
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.evaluate(t[i]).position, p[i], 1e-12);
    EXPECT_NEAR(s.evaluate(0).velocity, 0.1, 1e-12);
    EXPECT_NEAR(s.evaluate(1).velocity, 0.0, 1e-12);
    if (order == SplineOrder::MinJerk) {
      EXPECT_NEAR(s.evaluate(0).acceleration, 0.2, 1e-10);
      EXPECT_NEAR(s.evaluate(1).acceleration, 0.0, 1e-10);
    }
    // continuity of position, velocity and acceleration at the interior knot
    const auto a = s.evaluate(0.3 - 1e-9), b = s.evaluate(0.3 + 1e-9);
    EXPECT_NEAR(a.position, b.position, 1e-8);
    EXPECT_NEAR(a.velocity, b.velocity, 1e-7);
    EXPECT_NEAR(a.acceleration, b.acceleration, 1e-5);
  }
}

TEST(Spline, MinimumAccelerationOfTwoKnotsIsTheCubicAndDerivativesAreConsistent) {
  Spline s;
  const double t[2] = {1.0, 2.0}, p[2] = {0.0, 1.0};
  s.build(SplineOrder::MinAcceleration, t, p, 2, {}, {});
  EXPECT_NEAR(s.evaluate(1.5).position, 0.5, 1e-12);  // 3 tau^2 - 2 tau^3 at tau = 0.5
  EXPECT_NEAR(s.evaluate(1.5).velocity, 1.5, 1e-12);
  const double h = 1e-6;
  EXPECT_NEAR((s.evaluate(1.3 + h).position - s.evaluate(1.3 - h).position) / (2 * h), s.evaluate(1.3).velocity, 1e-8);
  EXPECT_NEAR(s.evaluate(5.0).position, 1.0, 1e-12);  // clamped after the end
}

TEST(Spline, RejectsBadKnots) {
  Spline s;
  const double t[2] = {1.0, 1.0}, p[2] = {0, 1};
  EXPECT_THROW(s.build(SplineOrder::MinJerk, t, p, 2, {}, {}), std::invalid_argument);
  EXPECT_THROW(s.build(SplineOrder::MinJerk, t, p, 1, {}, {}), std::invalid_argument);
}
