#pragma once
// The trajectory adjustment layer (paper III-B): a centroidal nonlinear MPC with online step adjustment.
// Direct multiple shooting over N knots of T seconds, forward Euler, every quantity per unit mass:
//   state  x_k = [c, cdot, h (angular momentum / m), p_L, p_R]            (15)
//   input  u_k = [beta_{i,j} (4 corners x 2 feet, 4 each), v_L, v_R]     (38)
// A corner force is f_ij = E_i beta_ij: E_i holds the 4 edges of the corner's linearised friction pyramid
// |f_x|, |f_y| <= mu f_z (foot frame), so beta >= 0 is the unilateral contact and the friction cone at once (as
// bounds: the KKT system is about 40 % smaller than with 16 pyramid rows per foot, and Ipopt + MUMPS 2x faster).
// Dynamics (paper eq. centroidal_dynamics, Euler):
//   c+ = c + T cdot;  cdot+ = cdot + T (g + f_ext + sum en_i f_ij);
//   h+ = h + T (tau_ext + sum en_i (R_i v_j + p_i - c) x f_ij);  p_i+ = p_i + (1 - frozen_i) T v_i
// Constraints: initial state; dynamics; friction pyramid per corner (beta >= 0); contact box R_nom'(p - p_nom) in
// [lo, hi]; discrete CBF on the CoM height g(z) = -(z - z_min)(z - z_max), g_{k+1} + (gamma - 1) g_k >= 0
// (paper eq. cbf_constraint) for k = 1 .. cbf_horizon (with forward Euler the height of knot 1 follows from the
// initial state alone, so the authors' k = 0 row can be infeasible for a measured state); forces of inactive
// feet are zero.
// Cost: CoM (z weight decaying along the horizon), angular momentum, contact position regularisation, corner
// force symmetry, nominal normal force (the paper's heuristic share), force rate of change.
// Exact first and second derivatives are written by hand (CentroidalMpc.cpp). Solved by Ipopt with a warm start
// from the previous solution; its KKT systems by our sparse LDL^T (KktLinearSolver.hpp), or MUMPS.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "stylewalk/control/Plan.hpp"
#include "stylewalk/io/Config.hpp"

namespace stylewalk::adjustment {

struct CentroidalMpcParams {
  int knots = 24;                  // N
  double sampling_time = 0.05;     // T_MPC, s
  double adjustment_prevention_time = 0.2;  // s before touchdown in which a landing can no longer move
  double friction = 0.33;          // static friction coefficient (4-face pyramid per corner)
  // Geometry, friction and boxes: the authors' simulation configuration (ergoCubGazeboV1_1), except friction (our
  // ground has 1.0). The cost weights are ours (docs/design/trajectory-adjustment.md): the authors' (com 2, angular
  // momentum 1, contact 20, force rate 10, symmetry 10, normal force 100 per corner) pin the centre of pressure to
  // the foot centres, and a 30 N chest push already topples the robot.
  Eigen::Vector2d corner_half = {0.11666, 0.04854};  // contact vertices (+-x, +-y) in the sole frame, m
  Eigen::Vector2d box_x = {-0.01, 0.01};       // step-adjustment box, contact frame x, m
  Eigen::Vector2d box_y_outward = {-0.01, 0.05};  // left foot y in [lo, hi]; mirrored for the right foot
  Eigen::Vector3d com_weight = {200, 200, 110};
  double angular_momentum_weight = 500;  // the robot configuration's value: the robot cannot make much h
  double contact_position_weight = 100;  // keeps undisturbed landings within 1 cm of the nominal ones
  Eigen::Vector3d force_rate_weight = {1, 1, 1};
  double force_symmetry_weight = 0.1;
  double force_weight = 10;
  // true: the nominal normal force on the mean of each foot's corners, so the centre of pressure is free inside
  // the foot; false (the authors'): per corner, which also pins it to the foot centre
  bool normal_force_per_foot = true;
  double velocity_regularisation = 1e-3;
  bool cbf = true;
  double com_z_min = 0.68, com_z_max = 0.71;  // m (the robot configuration; the simulation one has 0.72)
  int cbf_horizon = 2;
  double cbf_gamma = 0.1;
  // Ours, not the paper's: when a single foot is on the ground at the horizon's end, the capture point
  // c + cdot / omega of the last knot must lie inside that foot (scaled by terminal_capture_margin), so the plan
  // cannot let the CoM drift away from a stance foot whose swing ends beyond the horizon
  bool terminal_capture = false;
  double terminal_capture_margin = 1.0;
  double tolerance = 1e-3;         // Ipopt tol
  // acceptable_iterations > 0: Ipopt stops once that many consecutive iterates have an error below
  // acceptable_tolerance and a constraint violation below acceptable_constraint_violation. With 1, warm solves
  // take 3 iterations (median) / 8 (p99) instead of 4 / 10: p99 43.5 ms instead of 53.4 ms on the idle
  // development VM (0 = off: full solves to `tolerance`).
  int acceptable_iterations = 1;
  double acceptable_tolerance = 1e-2;
  // the dynamics residual the plan may have (m, m/s, m^2/s). 1e-4 lets most warm solves stop after their first
  // iteration (bench_adjustment: median 7.2 ms instead of 12.6; the mpc demo's lockstep real-time factor 2.23),
  // but in `demo --realtime` the solves got slower (p99 125-139 ms in three of four runs, 55 in one; 60 with
  // 1e-6), 11-14 failed in those three, and they fell after the stop (37.2-37.7 s)
  double acceptable_constraint_violation = 1e-6;
  // per solve (Ipopt 3.11's max_cpu_time counts across warm-started solves). A failed solve keeps the previous
  // plan, from which the next one starts further off: at 30, the first steps after a stop or a spot turn failed
  // in a row and the robot fell (random:3 at 22.9 s); the hardest solves there take 40-60 iterations
  int max_iterations = 80;
  // Ipopt mu_init of a warm-started solve: 1e-4 takes 2 iterations (median) where 1e-3 took 4; 1e-5 and 1e-6
  // take more again (the warm start is then too far from the central path)
  double warm_start_mu = 1e-4;
  // the KKT systems' linear solver: "ldlt" (ours, math::SparseLdlt through adjustment::KktLinearSolver: about 4x
  // faster per factorisation) or "mumps" (the one Debian's Ipopt ships)
  std::string linear_solver = "ldlt";
  static CentroidalMpcParams fromConfig(io::Config& c);
  void validate() const;
};

// Initial state of a solve, per unit mass where it applies.
struct MpcState {
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d ang_mom = Eigen::Vector3d::Zero();  // about the CoM, per unit mass
  Eigen::Vector3d external_force = Eigen::Vector3d::Zero();   // per unit mass, acts on the first knot only
  Eigen::Vector3d external_torque = Eigen::Vector3d::Zero();  // about the CoM, per unit mass
};

struct MpcSolution {
  bool ok = false;          // Ipopt converged (else the fields hold the shifted previous plan)
  int iterations = 0;
  double solve_ms = 0;
  // profile of the solve: our callbacks (objective, gradient, constraints; Jacobian; Hessian); the rest of
  // solve_ms is Ipopt itself, i.e. mostly the linear solver factorising and solving the KKT system
  double functions_ms = 0, jacobian_ms = 0, hessian_ms = 0;
  std::vector<Eigen::Vector3d> com, com_vel, ang_mom;  // N + 1 knots
  // adjusted landing of each foot's next touchdown inside the horizon (nominal where none); index into
  // the nominal contact sequence of that foot, -1 when no touchdown in the horizon
  Eigen::Vector3d landing[2];
  int landing_step[2] = {-1, -1};
  Eigen::Vector2d zmp = Eigen::Vector2d::Zero();   // from the first knot's corner forces
  std::vector<Eigen::Vector2d> zmps;               // per knot 0 .. N-1, from its corner forces
  std::array<std::array<Eigen::Vector3d, 4>, 2> forces0;  // per foot, corner: first knot, per unit mass
};

class CentroidalMpc {
 public:
  explicit CentroidalMpc(CentroidalMpcParams p = {});
  ~CentroidalMpc();

  // One solve at time t from `state`, with the nominal plan (contacts with timings and positions, CoM reference).
  // `adjusted` holds the current landing targets per foot step (updated by the caller from previous solutions).
  const MpcSolution& solve(double t, const MpcState& state, const control::Plan& nominal,
                           const control::ContactSequence adjusted[2]);

  const CentroidalMpcParams& params() const { return p_; }
  int variables() const;
  int constraints() const;
  int jacobianNonzeros() const;
  int hessianNonzeros() const;
  long failures() const { return failures_; }
  void setMaxIterations(int n) { p_.max_iterations = n; }  // e.g. to inject failures in tests
  void setColdStart(bool cold) { cold_ = cold; }            // benchmarks: no warm start

  // For the derivative tests: the problem of the last solve, evaluated at any x.
  struct Evaluator;
  const Evaluator& evaluator() const;
  struct Impl;  // the NLP (CentroidalMpc.cpp)

 private:
  void optimize();                                      // Ipopt on the prepared problem -> sol_'s status
  void readSolution(double t, const control::Plan& nominal);  // the trajectory, landings and ZMPs -> sol_
  CentroidalMpcParams p_;
  std::unique_ptr<Impl> impl_;
  MpcSolution sol_;
  long failures_ = 0;
  bool cold_ = false;
};

// Numerical access to the NLP (tests): objective, gradient, constraints, Jacobian (triplets), Lagrangian Hessian.
struct CentroidalMpc::Evaluator {
  virtual ~Evaluator() = default;
  virtual int n() const = 0;
  virtual int m() const = 0;
  virtual double objective(const Eigen::VectorXd& x) const = 0;
  virtual Eigen::VectorXd gradient(const Eigen::VectorXd& x) const = 0;
  virtual Eigen::VectorXd constraints(const Eigen::VectorXd& x) const = 0;
  virtual Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const = 0;  // dense, m x n
  virtual Eigen::MatrixXd hessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& lambda) const = 0;
  virtual Eigen::VectorXd solution() const = 0;
  virtual void bounds(Eigen::VectorXd& xl, Eigen::VectorXd& xu, Eigen::VectorXd& gl, Eigen::VectorXd& gu) const = 0;
};

}  // namespace stylewalk::adjustment
