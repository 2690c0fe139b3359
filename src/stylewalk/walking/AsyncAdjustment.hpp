#pragma once
// The NMPC in its own thread (`--realtime`): the control thread hands a solve over and, at a later tick, takes
// its solution once it is ready; until then the control layer keeps following the previous plan, so a late plan
// arrives late, as on a robot. One solve at a time.
//
// What is shared, and how: the inputs of a solve (time, initial state, iteration limit, the nominal plan and the
// adjusted contacts) are copied by the control thread into buffers of this object, which the worker reads while
// it solves; the solution lives in the CentroidalMpc, which only the worker touches while a solve runs. The
// control thread writes the buffers only while no solve runs (busy() false) and reads the solution only after
// ready() saw the worker's release of `done_` (acquire), so the two threads never access the same data at once.
// The mutex guards only the hand-over flag the worker sleeps on. The buffers keep their capacity between solves:
// no allocation in the 500 Hz loop once they have held the largest plan.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "stylewalk/adjustment/CentroidalMpc.hpp"

namespace stylewalk::walking {

class AsyncAdjustment {
 public:
  // `mpc` must outlive this object; `nominal` gives the buffers their capacity.
  AsyncAdjustment(adjustment::CentroidalMpc& mpc, const control::Plan& nominal);
  ~AsyncAdjustment();
  AsyncAdjustment(const AsyncAdjustment&) = delete;
  AsyncAdjustment& operator=(const AsyncAdjustment&) = delete;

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
  double solveMs() const { return solve_ms_; }              // its computation time (wall clock, in the worker)
  void wait();  // blocks until no solve runs (end of a run)

 private:
  void work();

  adjustment::CentroidalMpc& mpc_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false, stop_ = false;  // guarded by mutex_
  std::atomic<bool> done_{false};        // worker -> control thread: the solution is ready
  bool busy_ = false;                    // control thread only
  // the solve's inputs and outputs: the control thread's while !busy_, the worker's while it solves
  double t_ = 0;
  adjustment::MpcState state_;
  int max_iterations_ = 0;
  control::Plan nominal_;
  control::ContactSequence adjusted_[2];
  const adjustment::MpcSolution* solution_ = nullptr;
  double solve_ms_ = 0;
};

}  // namespace stylewalk::walking
