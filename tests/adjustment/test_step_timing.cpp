// The step timing QP (adjustment::StepTiming) against an independent reference: for a fixed touchdown the
// equality-constrained least squares in (u, b) has a closed form, and the reference scans the touchdown time.
#include <gtest/gtest.h>

#include <cmath>

#include "stylewalk/adjustment/StepTiming.hpp"

namespace sw = stylewalk;
using sw::adjustment::StepTiming;
using sw::adjustment::StepTimingInput;
using sw::adjustment::StepTimingParams;

namespace {
constexpr double kOmega = 3.7;

sw::control::Footstep step(double x, double y, double t_on, double t_off) {
  sw::control::Footstep s;
  s.position << x, y, 0;
  s.t_on = t_on, s.t_off = t_off;
  return s;
}

// Right foot in stance at the origin, the left foot swinging from t = 0 to its landing at (0.14, 0.18) at 0.6 s;
// the plan's DCM at t moves from the stance foot towards the landing.
struct Case {
  sw::control::Footstep stance = step(0, 0, -1, 0.8);
  sw::control::Footstep landing = step(0.14, 0.18, 0.6, 2.0);
  StepTimingInput in;
  Case(double t, const Eigen::Vector2d& dcm_error) {
    in.t = t, in.omega = kOmega, in.lift_off = 0, in.left_swings = true;
    in.dcm_ref << 0.02 + 0.05 * t, 0.03;
    in.com = in.dcm_ref + dcm_error, in.com_vel.setZero();  // the DCM is the CoM at rest
    in.swing_foot << 0.07, 0.18;
  }
};

struct Reference {
  Eigen::Vector2d landing;
  double t_on;
};

// Scans the touchdown over [t_lo, t_hi]; for each, u = u_nom + w_b / (w_u + w_b) (c - u_nom - b_nom) with
// c = u0 + (xi - u0) tau is the optimum of w_u |u - u_nom|^2 + w_b |b - b_nom|^2 subject to u + b = c.
Reference scan(const Case& c, const StepTimingParams& p, double t_lo, double t_hi) {
  const Eigen::Vector2d u0 = c.stance.position.head<2>(), u_nom = c.landing.position.head<2>();
  const Eigen::Vector2d error = c.in.com - c.in.dcm_ref;
  const Eigen::Vector2d xi = c.in.dcm_ref + error * (1 - p.dcm_deadband / error.norm());
  const double tau_nom = std::exp(kOmega * (c.landing.t_on - c.in.t));
  const Eigen::Vector2d b_nom = u0 + (c.in.dcm_ref - u0) * tau_nom - u_nom;
  const double w_u = 1 / (p.step_scale * p.step_scale), w_b = 1 / (p.offset_scale * p.offset_scale);
  const double w_tau = 1 / std::pow(kOmega * p.timing_scale * tau_nom, 2);
  Reference best{u_nom, c.landing.t_on};
  double best_cost = INFINITY;
  for (int i = 0; i <= 20000; ++i) {
    const double T = t_lo + (t_hi - t_lo) * i / 20000.0, tau = std::exp(kOmega * (T - c.in.t));
    const Eigen::Vector2d target = u0 + (xi - u0) * tau;
    const Eigen::Vector2d u = u_nom + w_b / (w_u + w_b) * (target - u_nom - b_nom), b = target - u;
    const double cost = w_u * (u - u_nom).squaredNorm() + w_tau * std::pow(tau - tau_nom, 2) + w_b * (b - b_nom).squaredNorm();
    if (cost < best_cost) best_cost = cost, best = {u, T};
  }
  return best;
}
}  // namespace

TEST(StepTiming, AnUndisturbedStepStaysAsPlanned) {
  Case c(0.2, Eigen::Vector2d(0.01, -0.01));  // within the deadband
  StepTiming st;
  const auto r = st.step(c.in, &c.stance, &c.landing);
  EXPECT_FALSE(r.adapted);
  EXPECT_EQ(r.landing, c.landing.position.head<2>());
  EXPECT_EQ(r.t_on, c.landing.t_on);
  EXPECT_FALSE(st.step(c.in, nullptr, nullptr).adapted);  // double support: nothing to adapt
}

TEST(StepTiming, MatchesTheScannedOptimumAndMovesTheStepAlongTheError) {
  for (const Eigen::Vector2d& error : {Eigen::Vector2d(0.06, 0.0), Eigen::Vector2d(0.0, 0.05), Eigen::Vector2d(-0.04, -0.03)}) {
    Case c(0.25, error);
    StepTimingParams p;
    p.reach_x = {-1, 1}, p.reach_y = {-1, 1};  // reach inactive: the reference has no inequalities
    p.swing_speed = 100;
    StepTiming st(p);
    const auto r = st.step(c.in, &c.stance, &c.landing);
    ASSERT_TRUE(r.adapted);
    const Reference ref = scan(c, p, p.min_swing_time, c.landing.t_on);
    EXPECT_NEAR(r.t_on, ref.t_on, 2e-4) << error.transpose();
    EXPECT_NEAR((r.landing - ref.landing).norm(), 0, 1e-3) << error.transpose();
    EXPECT_GT((r.landing - c.landing.position.head<2>()).dot(error), 0) << error.transpose();
    EXPECT_LE(r.t_on, c.landing.t_on + 1e-12);  // never later than planned
  }
}

TEST(StepTiming, ALargeErrorHitsTheReachAndLandsEarlier) {
  Case c(0.2, Eigen::Vector2d(0.0, 0.3));  // far out to the left: beyond what the left foot can reach
  StepTimingParams p;
  StepTiming st(p);
  const auto r = st.step(c.in, &c.stance, &c.landing);
  ASSERT_TRUE(r.adapted);
  EXPECT_NEAR(r.landing.y(), p.reach_y[1], 1e-6);  // at the outward reach of the stance (right) foot's frame
  EXPECT_LT(r.t_on, c.landing.t_on - 0.1);
  EXPECT_GE(r.t_on, c.in.lift_off + p.min_swing_time - 1e-9);
  // the layer never lets a committed touchdown recede
  c.in.latest = r.t_on - 0.05;
  EXPECT_LE(st.step(c.in, &c.stance, &c.landing).t_on, c.in.latest + 1e-9);
}

TEST(StepTiming, TheFilteredErrorFollowsTheMeasuredDcm) {
  Case c(0.2, Eigen::Vector2d(0.0, 0.0));
  StepTimingParams p;
  p.filter_time = 0.04;
  StepTiming st(p);
  st.step(c.in, nullptr, nullptr);
  c.in.com.x() += 0.1;  // a step in the measured DCM
  for (int i = 0; i < 20; ++i) st.step(c.in, nullptr, nullptr);  // 40 ms: one time constant
  EXPECT_NEAR(st.dcmError().x(), 0.1 * (1 - std::exp(-1.0)), 5e-3);
}

TEST(StepTiming, ARangeWithItsBoundsSwappedIsBadInput) {
  sw::io::Config c = sw::io::Config::fromString("[adjustment.step_timing]\nreach_y_min = 0.3\nreach_y_max = 0.2\n");
  try {
    StepTimingParams::fromConfig(c);
    FAIL() << "accepted";
  } catch (const sw::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("adjustment.step_timing.reach_y_min"), std::string::npos) << e.what();
  }
}
