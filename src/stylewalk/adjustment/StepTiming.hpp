#pragma once
// Step timing adaptation (ours, not the paper's; after Khadiv et al., "Walking control based on step timing
// adaptation", IEEE T-RO 2020). The paper's contact sequence has fixed timing: a push early in a single support
// can only be met by a landing moved inside a small box, at the planned time. This layer re-chooses, at every
// control tick of a single support, where the swinging foot lands and when, so that the measured divergent
// component of motion (DCM) xi = c + cdot / omega ends the step with the offset from the landing that the plan
// had. About the stance foot u0, the linear inverted pendulum gives
//   xi(T) = u0 + (xi(t) - u0) tau,   tau = exp(omega (T - t))                                   (DCM evolution)
// and with the landing u, tau and the DCM offset b at touchdown as variables, one small QP per tick:
//   min |u - u_nom|^2 / s_u^2 + ((tau - tau_nom) / (omega s_T tau_nom))^2 + |b - b_nom|^2 / s_b^2
//   s.t. u + b - (xi - u0) tau = u0;   tau in [exp(omega T_min), exp(omega T_nom)];   u in the stance foot's reach
// b_nom is the offset the plan's own DCM would have at the planned touchdown, so an undisturbed step stays as
// planned. The timing term is relative (about (dT / s_T)^2), so its weight does not depend on how long the swing
// still lasts. Touchdowns only come earlier, never later than planned: the foot's landing then overlaps the
// plan's double support instead of the other foot's next swing; the caller moves the later steps as much earlier.
#include <limits>

#include <Eigen/Dense>

#include "stylewalk/control/Plan.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/math/QpSolver.hpp"

namespace stylewalk::adjustment {

struct StepTimingParams {
  bool enabled = false;         // adjustment.mode "timing" turns it on as well
  double step_scale = 0.05;     // s_u, m: a landing moved this far costs as much as ...
  double timing_scale = 0.05;   // s_T, s: ... a touchdown this much earlier, or ...
  double offset_scale = 0.01;   // s_b, m: ... a DCM offset at touchdown this far from the planned one
  // m: the part of the DCM error the stance foot's centre of pressure absorbs (the CoM-ZMP controller); below it
  // the step is left as planned, so the measured DCM's oscillation within a step does not move every landing
  double dcm_deadband = 0.03;
  // s, low-pass of the DCM error: the measured CoM velocity of the position-controlled robot swings by up to
  // 0.5 m/s within 50 ms during a swing, which would move the landing by as much
  double filter_time = 0.04;
  double min_swing_time = 0.3;  // s, the shortest swing (lift-off to touchdown) it may set
  // s before touchdown from which the landing no longer changes; also the soonest touchdown it sets (a bound
  // relative to now alone would recede tick after tick and the foot never land)
  double freeze_time = 0.05;
  double swing_speed = 1.2;     // m/s, the swing foot's largest mean speed from where it is to its landing
  // m, s: a change smaller than both is not passed on (the swing-foot planner replans at each change)
  double hysteresis_position = 0.005, hysteresis_time = 0.005;
  // the landing in the stance sole's frame: x forward in [lo, hi]; y away from the stance foot in [lo, hi] (the
  // lower bound keeps the feet from colliding)
  Eigen::Vector2d reach_x = {-0.30, 0.40};
  Eigen::Vector2d reach_y = {0.14, 0.40};
  static StepTimingParams fromConfig(io::Config& c);
};

// The state of one tick, in the plan's (the odometry's) world frame.
struct StepTimingInput {
  double t = 0, dt = 0.002;
  Eigen::Vector2d com = Eigen::Vector2d::Zero(), com_vel = Eigen::Vector2d::Zero();  // measured
  Eigen::Vector2d dcm_ref = Eigen::Vector2d::Zero();  // the plan's DCM at t
  double omega = 3.7;                                  // sqrt(g / CoM height), 1/s
  Eigen::Vector2d swing_foot = Eigen::Vector2d::Zero();  // the swing foot's desired position now
  double lift_off = 0;                                   // s, when the swing began
  // s, the latest touchdown allowed: the one this swing was last given (an adapted touchdown never recedes, or
  // "as soon as possible" would recede with every tick); +inf: the plan's
  double latest = std::numeric_limits<double>::infinity();
  bool left_swings = true;                               // which foot swings (sets the outward side)
};

struct StepTimingResult {
  Eigen::Vector2d landing = Eigen::Vector2d::Zero();
  double t_on = 0;
  bool adapted = false;  // differs from the plan's
};

class StepTiming {
 public:
  explicit StepTiming(StepTimingParams p = {});
  // One control tick: filters the DCM error; in a single support (`stance`: the foot's step in contact,
  // `landing`: the next step of the foot swinging above it; both null otherwise) the landing and its time.
  // Without a DCM error beyond the deadband: the plan's landing and time.
  StepTimingResult step(const StepTimingInput& in, const control::Footstep* stance, const control::Footstep* landing);
  const Eigen::Vector2d& dcmError() const { return error_; }  // filtered, m
  const StepTimingParams& params() const { return p_; }
  long failures() const { return failures_; }  // QPs that failed (the plan's landing was kept)

 private:
  bool solve(const StepTimingInput& in, const Eigen::Vector2d& dcm, const control::Footstep& stance,
             const control::Footstep& landing, double t_min, double t_max);  // touchdown in [t + t_min, t + t_max]

  StepTimingParams p_;
  math::QpProblem qp_;
  math::QpSolver solver_;
  Eigen::Vector2d error_ = Eigen::Vector2d::Zero();
  bool started_ = false;
  long failures_ = 0;
};

}  // namespace stylewalk::adjustment
