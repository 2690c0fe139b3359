#pragma once
// Trajectory adjustment inside the walking stack (paper III-C): when the centroidal NMPC solves (every T_MPC, in
// the control tick or in its own thread), from which initial state (mpc: the measured one; rhp: its own
// prediction), with which external force, and how each solution enters the control plan (the landings of the
// steps still in the air, the centroidal references).
#include <memory>

#include <nlohmann/json.hpp>

#include "stylewalk/adjustment/CentroidalMpc.hpp"
#include "stylewalk/adjustment/Disturbance.hpp"
#include "stylewalk/io/Timing.hpp"
#include "stylewalk/walking/AsyncAdjustment.hpp"

namespace stylewalk::walking {

// Timing: Mpc with step timing adaptation (adjustment::StepTiming) on the control tick
enum class AdjustMode { None, Mpc, Rhp, Timing };

struct AdjustmentParams {
  adjustment::CentroidalMpcParams mpc;
  AdjustMode mode = AdjustMode::Mpc;  // Mpc, Timing (as Mpc here) or Rhp (None has no Adjustment)
  // mpc: initial state = predicted + gain d for CoM position, CoM velocity and angular momentum, where d is the
  // innovation (measured - predicted) through a first-order low-pass of these time constants (s; 0 = none)
  Eigen::Vector3d feedback_gain = {1.0, 0.0, 0.0};
  Eigen::Vector3d feedback_filter_time = Eigen::Vector3d::Zero();
  adjustment::DisturbanceParams disturbance;
  bool threaded = false;  // the NMPC in its own thread (AsyncAdjustment); false: in the control tick
  double inject_failures_from = 0, inject_failures_for = 0;  // s, a test hook: those solves get 0 iterations
};

// What the adjustment needs of the estimation, every tick.
struct AdjustmentFeedback {
  Eigen::Vector3d com, com_vel, ang_mom;      // measured (legged odometry)
  Eigen::Vector3d external_force;             // the tick's estimate (averaged until the next solve)
  Eigen::Vector3d external_torque;            // about the CoM, per unit mass
};

class Adjustment {
 public:
  // control_dt: the tick (T_MPC must be a multiple of it); nominal: gives the thread's buffers their capacity.
  Adjustment(const AdjustmentParams& p, double control_dt, const control::Plan& nominal);

  // One control tick at t: in lockstep a due solve runs now; threaded, a finished solve is applied and a due one
  // handed over. Solutions go into `control` (solved on `nominal`). Returns the ms this call spent solving.
  double step(double t, const AdjustmentFeedback& fb, const control::Plan& nominal, control::Plan& control);
  void finish();  // threaded: waits for the solve in flight and counts its time (it is not applied)

  const io::TimingStats& timing() const { return timing_; }
  const Eigen::Vector3d& externalForce() const { return external_force_; }  // given to the last solve
  long failedSolves() const { return failed_solves_; }  // solutions applied that had not converged
  void addSummary(nlohmann::json& s) const;

 private:
  adjustment::MpcState initialState(double t, const AdjustmentFeedback& fb, const control::Plan& control);
  // Threaded: one solve on the plan's start before the run (Ipopt's first solve sets up its structures: 60-90 ms
  // on 2 cores, past T_MPC), so that a run paced to the wall clock does not begin with a missed period.
  void warmUp(const control::Plan& nominal);
  // the innovation of this tick (measured - predicted, per quantity) into its low-pass
  void filterInnovation(double t, const AdjustmentFeedback& fb, const control::Plan& control);
  int iterations(double t) const;  // the iteration limit of the solve at t (fault injection)
  // the solution of the solve at t_solve, on `nominal`, into the control plan at t_now (>= t_solve)
  void apply(const adjustment::MpcSolution& sol, double t_solve, double t_now, const control::Plan& nominal,
             control::Plan& control);

  AdjustmentParams p_;
  int ticks_per_solve_;
  double dt_;
  Eigen::Vector3d innovation_[3];  // filtered measured - predicted: CoM, CoM velocity, angular momentum
  long tick_ = 0;
  adjustment::CentroidalMpc mpc_;
  std::unique_ptr<AsyncAdjustment> async_;  // threaded: the NMPC's thread (declared after mpc_: stops first)
  bool due_ = false;                        // threaded: a solve is due and waits for the previous one
  adjustment::DisturbanceWindow disturbance_;  // the estimates between two solves -> external_force_
  Eigen::Vector3d external_force_ = Eigen::Vector3d::Zero();
  io::TimingStats timing_;
  long failed_solves_ = 0;
  double max_adjustment_ = 0;
  nlohmann::json max_adjustment_at_ = nullptr;
};

}  // namespace stylewalk::walking
