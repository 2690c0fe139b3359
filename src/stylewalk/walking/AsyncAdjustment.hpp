#pragma once
// The NMPC in its own thread (`--realtime`): the control thread hands a solve over and, at a later tick, takes
// its solution once it is ready; until then the control layer keeps following the previous plan, so a late plan
// arrives late, as on a robot. One solve at a time.
//
// The hand-over is io::Worker's: the control thread copies the inputs of a solve (time, initial state, iteration
// limit, the nominal plan and the adjusted contacts) into buffers of this object while the worker is idle and
// reads the solution, which lives in the CentroidalMpc, once it is idle again. The buffers keep their capacity
// between solves: no allocation in the 500 Hz loop once they have held the largest plan.
#include "stylewalk/adjustment/CentroidalMpc.hpp"
#include "stylewalk/io/Worker.hpp"

namespace stylewalk::walking {

class AsyncAdjustment {
 public:
  // `mpc` must outlive this object; `nominal` gives the buffers their capacity.
  AsyncAdjustment(adjustment::CentroidalMpc& mpc, const control::Plan& nominal);

  // Control thread. A solve was handed over and its solution not yet taken.
  bool busy() const { return busy_; }
  // Control thread, only when !busy(): copies the inputs and wakes the worker.
  void request(double t, const adjustment::MpcState& state, int max_iterations, const control::Plan& nominal,
               const control::ContactSequence adjusted[2]);
  // Control thread: the finished solve (then busy() is false again), or null while it runs. The solution, time(),
  // nominal() and solveMs() stay valid until the next request().
  const adjustment::MpcSolution* ready();
  double time() const { return t_; }                        // of the solve
  const control::Plan& nominal() const { return nominal_; } // the nominal plan it was given
  double solveMs() { return worker_.lastMs(); }             // its computation time (wall clock, in the worker)
  void wait() { worker_.wait(); }  // blocks until no solve runs (end of a run)

 private:
  adjustment::CentroidalMpc& mpc_;
  bool busy_ = false;  // a solve was handed over and its solution not yet taken
  // the solve's inputs and output: the control thread's while the worker is idle
  double t_ = 0;
  adjustment::MpcState state_;
  int max_iterations_ = 0;
  control::Plan nominal_;
  control::ContactSequence adjusted_[2];
  const adjustment::MpcSolution* solution_ = nullptr;
  io::Worker worker_;  // last: its thread starts once the buffers exist, and stops before they go
};

}  // namespace stylewalk::walking
