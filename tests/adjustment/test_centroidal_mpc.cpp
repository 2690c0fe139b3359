// The centroidal NMPC: hand-written derivatives against finite differences, feasibility of its solutions,
// step adjustment under a lateral disturbance, and our KKT solver against MUMPS.
#include <gtest/gtest.h>

#include <random>

#include "stylewalk/adjustment/CentroidalMpc.hpp"
#include "stylewalk/adjustment/Disturbance.hpp"
#include "stylewalk/generation/SimplePlanner.hpp"
#include "stylewalk/io/Config.hpp"
#include "stylewalk/robot/Posture.hpp"

namespace adj = stylewalk::adjustment;
namespace gen = stylewalk::generation;
namespace robot = stylewalk::robot;

namespace {

gen::SimplePlan nominalPlan() { return gen::planFromStandingPosture({}, robot::loadModel(robot::defaultModelPath())); }

adj::MpcState referenceState(const stylewalk::control::Plan& plan, double t) {
  adj::MpcState s;
  const auto r = plan.centroidal.at(t);
  s.com = r.com, s.com_vel = r.com_vel;
  return s;
}

struct MpcTest : ::testing::Test {
  gen::SimplePlan plan = nominalPlan();
  stylewalk::control::ContactSequence adjusted[2] = {plan.plan.feet[0], plan.plan.feet[1]};
};

}  // namespace

struct MpcDerivatives : MpcTest, ::testing::WithParamInterface<bool> {};

TEST_P(MpcDerivatives, MatchFiniteDifferences) {
  adj::CentroidalMpcParams p;
  p.knots = 6, p.sampling_time = 0.1, p.cbf_horizon = 3;  // small enough for dense finite differences
  p.normal_force_per_foot = GetParam();
  p.terminal_capture = true;  // its rows too
  adj::CentroidalMpc mpc(p);
  mpc.solve(1.9, referenceState(plan.plan, 1.9), plan.plan, adjusted);  // right foot in the air, lands at 2.1
  const auto& ev = mpc.evaluator();
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  Eigen::VectorXd x = ev.solution() + 0.05 * Eigen::VectorXd::NullaryExpr(ev.n(), [&] { return N(rng); });
  const Eigen::VectorXd lambda = Eigen::VectorXd::NullaryExpr(ev.m(), [&] { return N(rng); });
  const double h = 1e-6, sigma = 0.7;
  const Eigen::MatrixXd J = ev.jacobian(x);
  const Eigen::VectorXd grad = ev.gradient(x);
  const Eigen::MatrixXd H = ev.hessian(x, sigma, lambda);
  double jac_err = 0, grad_err = 0, hess_err = 0;
  for (int k = 0; k < ev.n(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h, xm[k] -= h;
    jac_err = std::max(jac_err, ((ev.constraints(xp) - ev.constraints(xm)) / (2 * h) - J.col(k)).lpNorm<Eigen::Infinity>());
    grad_err = std::max(grad_err, std::abs((ev.objective(xp) - ev.objective(xm)) / (2 * h) - grad[k]) / (1 + std::abs(grad[k])));
    const Eigen::VectorXd lp = sigma * ev.gradient(xp) + ev.jacobian(xp).transpose() * lambda;
    const Eigen::VectorXd lm = sigma * ev.gradient(xm) + ev.jacobian(xm).transpose() * lambda;
    hess_err = std::max(hess_err, ((lp - lm) / (2 * h) - H.col(k)).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LT(jac_err, 1e-6);
  EXPECT_LT(grad_err, 1e-6);
  EXPECT_LT(hess_err, 1e-5);
  EXPECT_LT((H - H.transpose()).lpNorm<Eigen::Infinity>(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(NormalForce, MpcDerivatives, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "PerFoot" : "PerCorner"; });

namespace {
// Every corner force of the first knot inside its friction pyramid |f_x|, |f_y| <= mu f_z (foot frame; in the
// world, whatever the foot's yaw: |f_xy| <= sqrt(2) mu f_z). The pyramid is the variables' bound beta >= 0.
double frictionExcess(const adj::MpcSolution& sol, double mu) {
  double excess = 0;
  for (const auto& foot : sol.forces0)
    for (const auto& f : foot) excess = std::max({excess, -f.z(), f.head<2>().norm() - std::sqrt(2.0) * mu * f.z()});
  return excess;
}

void expectFeasible(const adj::CentroidalMpc& mpc) {
  const auto& ev = mpc.evaluator();
  const Eigen::VectorXd x = ev.solution();
  const Eigen::VectorXd g = ev.constraints(x);
  Eigen::VectorXd xl, xu, gl, gu;
  ev.bounds(xl, xu, gl, gu);
  // equalities (initial state, dynamics), inequalities (box, CBF) and bounds (the friction pyramids' edge weights)
  // within the constraint violation a solve may stop at (acceptable_constraint_violation)
  const double tol = mpc.params().acceptable_constraint_violation;
  double eq = 0, ineq = 0;
  for (int r = 0; r < ev.m(); ++r) {
    if (gl[r] == gu[r]) {
      eq = std::max(eq, std::abs(g[r] - gl[r]));
    } else {
      ineq = std::max(ineq, std::max(gl[r] - g[r], g[r] - gu[r]));
    }
  }
  EXPECT_LT(eq, tol);
  EXPECT_LT(ineq, tol);
  EXPECT_LT(std::max((xl - x).maxCoeff(), (x - xu).maxCoeff()), tol);
}
}  // namespace

TEST_F(MpcTest, UndisturbedSolutionIsFeasibleAndKeepsTheNominalSteps) {
  adj::CentroidalMpc mpc;
  for (double t = 1.6; t < 2.4; t += 0.05) {
    const auto& sol = mpc.solve(t, referenceState(plan.plan, t), plan.plan, adjusted);
    ASSERT_TRUE(sol.ok) << t;
    expectFeasible(mpc);
    EXPECT_LT(frictionExcess(sol, mpc.params().friction), 1e-6) << t;
    for (int i = 0; i < 2; ++i) {
      if (sol.landing_step[i] < 0) continue;
      EXPECT_LT((sol.landing[i] - plan.plan.feet[i].steps[sol.landing_step[i]].position).head<2>().norm(), 0.01) << t;
    }
  }
}

TEST_F(MpcTest, LateralDisturbanceMovesTheNextStepTowardsItInsideTheBox) {
  adj::CentroidalMpcParams p;
  p.max_iterations = 200;  // a cold start far from the reference
  adj::CentroidalMpc mpc(p);
  const double t = 1.6;  // right foot swinging, lands at 2.1
  auto s = referenceState(plan.plan, t);
  s.com_vel.y() -= 0.25;  // the robot is being pushed to its right
  s.external_force = Eigen::Vector3d(0, -68.0 / 56.65, 0);
  const auto& sol = mpc.solve(t, s, plan.plan, adjusted);
  ASSERT_TRUE(sol.ok);
  expectFeasible(mpc);
  ASSERT_GE(sol.landing_step[1], 0);
  const auto& nominal = plan.plan.feet[1].steps[sol.landing_step[1]].position;
  const double dy = sol.landing[1].y() - nominal.y();
  EXPECT_LT(dy, -0.005);                             // outward (to the right): 8.8 mm with the default weights
  EXPECT_GE(dy, -mpc.params().box_y_outward.y() - 1e-6);  // never outside its box
}

// Our KKT solver (adjustment.linear_solver "ldlt", the default) against the MUMPS that Ipopt ships: the same
// plans, warm-started along a walk and cold under a push.
TEST_F(MpcTest, OurLinearSolverAndMumpsGiveTheSamePlans) {
  adj::CentroidalMpcParams ours, mumps;
  mumps.linear_solver = "mumps";
  adj::CentroidalMpc a(ours), b(mumps);
  auto s = referenceState(plan.plan, 1.6);
  s.com_vel.y() -= 0.25;
  for (double t = 1.6; t < 2.2; t += 0.05) {
    const auto& sa = a.solve(t, s, plan.plan, adjusted);
    const auto& sb = b.solve(t, s, plan.plan, adjusted);
    ASSERT_TRUE(sa.ok && sb.ok) << t;
    EXPECT_EQ(sa.iterations, sb.iterations) << t;
    for (size_t k = 0; k < sa.com.size(); ++k) {
      EXPECT_LT((sa.com[k] - sb.com[k]).norm(), 1e-6) << t << " knot " << k;
      EXPECT_LT((sa.ang_mom[k] - sb.ang_mom[k]).norm(), 1e-6) << t << " knot " << k;
    }
    for (int i = 0; i < 2; ++i) EXPECT_LT((sa.landing[i] - sb.landing[i]).norm(), 1e-6) << t;
    s = referenceState(plan.plan, t + 0.05);
  }
}

TEST(MpcParams, RejectsAnUnknownLinearSolver) {
  auto c = stylewalk::io::Config::fromString("[adjustment]\nlinear_solver = \"ma57\"\n");
  try {
    adj::CentroidalMpcParams::fromConfig(c);
    FAIL() << "accepted ma57";
  } catch (const stylewalk::io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("adjustment.linear_solver"), std::string::npos) << e.what();
  }
}

TEST_F(MpcTest, AFootInTheAirWithoutAPlannedLandingKeepsItsLastContact) {
  // The network has not generated the right foot's next step yet: it lifts off inside the horizon and lands
  // beyond the plan. Its contact position must stay at the step it left (not jump to the sequence's first step,
  // whose box, 0.3 m behind, made the problem infeasible).
  auto& right = plan.plan.feet[1].steps;
  ASSERT_GE(right.size(), 3u);
  right.resize(2);  // step 1 lands at 2.1 s; it lifts off at its t_off, and no step follows
  adjusted[1].steps.resize(2);
  const double t = right[1].t_off - 0.3;
  ASSERT_GT((right[1].position - right[0].position).head<2>().norm(), 0.1);
  adj::CentroidalMpc mpc;
  const auto& sol = mpc.solve(t, referenceState(plan.plan, t), plan.plan, adjusted);
  ASSERT_TRUE(sol.ok);
  expectFeasible(mpc);
  EXPECT_EQ(sol.landing_step[1], -1);  // no touchdown of the right foot in the horizon
}

TEST_F(MpcTest, AFrozenLandingOutsideItsBoxStaysWhereItIs) {
  // A landing adjusted to its box's edge, then frozen (inside adjustment_prevention_time), then the nominal
  // regenerated so that the landing lies 2 mm beyond that edge: the landing cannot move, so its box holds it.
  // Without that the problem is infeasible (Ipopt's restoration failed at every stop of the mpc experiment).
  adj::CentroidalMpc mpc;
  const double t_on = plan.plan.feet[1].steps[1].t_on;  // the right foot lands at 2.1 s
  const double t = t_on - 0.5 * mpc.params().adjustment_prevention_time;
  ASSERT_GT(t, plan.plan.feet[1].steps[0].t_off);  // in the air
  auto& landing = adjusted[1].steps[1].position;
  landing.y() -= mpc.params().box_y_outward.y() + 0.002;  // outward (right): beyond the box
  const auto& sol = mpc.solve(t, referenceState(plan.plan, t), plan.plan, adjusted);
  ASSERT_TRUE(sol.ok);
  expectFeasible(mpc);
  ASSERT_EQ(sol.landing_step[1], 1);
  EXPECT_LT((sol.landing[1] - landing).norm(), 1e-6);
}

TEST_F(MpcTest, TerminalCaptureKeepsTheCapturePointOnTheStanceFoot) {
  // The right foot lifts off and its landing is beyond the plan: single support on the left at the horizon's
  // end, while the nominal CoM heads for the right foot's next step. With terminal_capture the last knot's
  // capture point lies inside the left foot; without, the plan lets it leave the foot.
  auto& right = plan.plan.feet[1].steps;
  right.resize(2);
  adjusted[1].steps.resize(2);
  const double t = right[1].t_off + 0.7 - 1.2;  // the horizon ends 0.7 s after the right lift-off
  ASSERT_GE(plan.plan.feet[0].activeAt(t + 1.2), 0);
  ASSERT_LT(plan.plan.feet[1].activeAt(t + 1.2), 0);
  auto capture = [&](bool on) {
    adj::CentroidalMpcParams p;
    p.terminal_capture = on;
    adj::CentroidalMpc mpc(p);
    auto state = referenceState(plan.plan, t);
    state.com_vel.y() -= 0.1;  // a nudge towards the swing side
    const auto& sol = mpc.solve(t, state, plan.plan, adjusted);
    EXPECT_TRUE(sol.ok) << on;
    const double omega = std::sqrt(9.81 / plan.plan.centroidal.at(t + 1.2).com.z());
    const int idx = plan.plan.feet[0].activeAt(t + 1.2);
    const auto& left = plan.plan.feet[0].steps[static_cast<size_t>(idx)];
    // the left foot lands inside the horizon: where the NMPC put it (it may move it to capture the CoM)
    const Eigen::Vector3d at = sol.landing_step[0] == idx ? sol.landing[0] : left.position;
    const Eigen::Vector2d xi = sol.com.back().head<2>() + sol.com_vel.back().head<2>() / omega;
    return Eigen::Vector2d(stylewalk::math::rotZ(left.yaw).topLeftCorner<2, 2>().transpose() * (xi - at.head<2>()));
  };
  const adj::CentroidalMpcParams d;
  const Eigen::Vector2d off = capture(false), on = capture(true);
  EXPECT_GT(std::max(std::abs(off.x()) - d.corner_half.x(), std::abs(off.y()) - d.corner_half.y()), 0.01);
  EXPECT_LE(std::abs(on.x()), d.corner_half.x() + 1e-6);
  EXPECT_LE(std::abs(on.y()), d.corner_half.y() + 1e-6);
}

TEST_F(MpcTest, LowFrictionBoundsTheCornerForces) {
  // the same push on a slippery floor: the lateral forces that stop the CoM must stay inside the pyramids
  adj::CentroidalMpcParams p;
  p.max_iterations = 200;
  adj::CentroidalMpc free_mpc(p);
  p.friction = 0.02;
  adj::CentroidalMpc mpc(p);
  const double t = 1.6;
  auto s = referenceState(plan.plan, t);
  s.com_vel.y() -= 0.25;
  s.external_force = Eigen::Vector3d(0, -68.0 / 56.65, 0);
  const auto& loose = free_mpc.solve(t, s, plan.plan, adjusted);
  ASSERT_TRUE(loose.ok);
  ASSERT_GT(frictionExcess(loose, 0.02), 0.01);  // with mu 0.33 the plan uses more than mu 0.02 allows
  const auto& sol = mpc.solve(t, s, plan.plan, adjusted);
  ASSERT_TRUE(sol.ok);
  expectFeasible(mpc);
  EXPECT_LT(frictionExcess(sol, 0.02), 1e-6);
}

TEST_F(MpcTest, SolverFailureKeepsTheShiftedPreviousPlan) {
  adj::CentroidalMpc mpc;
  const auto first = mpc.solve(1.6, referenceState(plan.plan, 1.6), plan.plan, adjusted);
  ASSERT_TRUE(first.ok);
  mpc.setMaxIterations(0);
  const auto state = referenceState(plan.plan, 1.65);
  const auto& sol = mpc.solve(1.65, state, plan.plan, adjusted);
  EXPECT_FALSE(sol.ok);
  EXPECT_EQ(mpc.failures(), 1);
  // the plan kept is the previous one shifted by a knot, its inputs re-integrated from the new state:
  // it starts at the state, obeys the dynamics and stays close to the previous prediction
  ASSERT_EQ(sol.com.size(), first.com.size());
  EXPECT_LT((sol.com[0] - state.com).norm(), 1e-12);
  const auto& ev = mpc.evaluator();
  Eigen::VectorXd xl, xu, gl, gu;
  ev.bounds(xl, xu, gl, gu);
  const Eigen::VectorXd g = ev.constraints(ev.solution());
  const int dyn_rows = 15 * mpc.params().knots + 15;
  EXPECT_LT((g.head(dyn_rows) - gl.head(dyn_rows)).lpNorm<Eigen::Infinity>(), 1e-9);
  for (size_t k = 1; k + 1 < sol.com.size(); ++k) EXPECT_LT((sol.com[k] - first.com[k + 1]).norm(), 0.02);
}

// The disturbance of the first knot: the window mean of the estimate, zero below the threshold, saturated.
TEST(Disturbance, WindowMeanThresholdAndSaturation) {
  adj::DisturbanceWindow w({0.7, 2.0, true});
  // a 20 ms lift-off peak of 0.9 N/kg in a 50 ms window: its mean (0.36) is below the threshold
  for (int i = 0; i < 25; ++i) w.add(Eigen::Vector3d(0, i < 10 ? 0.9 : 0.0, 0));
  EXPECT_EQ(w.take(), Eigen::Vector3d::Zero());
  // a push of 1.2 N/kg over the whole window passes as it is; alternating readings average out
  for (int i = 0; i < 25; ++i) w.add(Eigen::Vector3d(0, 1.2, 0) + Eigen::Vector3d(i % 2 ? 3.0 : -3.0, 0, 0));
  EXPECT_TRUE(w.take().isApprox(Eigen::Vector3d(-0.12, 1.2, 0), 1e-12));
  // beyond max the direction is kept and the norm saturated
  for (int i = 0; i < 25; ++i) w.add(Eigen::Vector3d(3.0, 4.0, 0));
  EXPECT_TRUE(w.take().isApprox(Eigen::Vector3d(1.2, 1.6, 0), 1e-12));
  // an empty window is no disturbance
  EXPECT_EQ(w.take(), Eigen::Vector3d::Zero());
  // without the window mean: the sample of the solve tick (the reference implementation)
  adj::DisturbanceWindow s({0.7, 2.0, false});
  s.add(Eigen::Vector3d(0, 5.0, 0));
  s.add(Eigen::Vector3d(0, 0.8, 0));
  EXPECT_TRUE(s.take().isApprox(Eigen::Vector3d(0, 0.8, 0), 1e-12));
}
