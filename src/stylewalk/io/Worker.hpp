#pragma once
// One job at a time in its own thread: the one hand-over protocol of every background part of the stack (the
// NMPC's solves, the network's trajectories). The owner writes the job's inputs while the worker is idle, hands
// them over with submit(), and reads the job's outputs once idle() is true again. The mutex orders each hand-over
// both ways, so the two threads never touch the job's data at once; a job allocates only what it allocates itself.
#include <sched.h>

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace stylewalk::io {

// The calling thread's nice value raised by `by` and its policy SCHED_BATCH (Linux: per thread; the threads it
// starts later inherit both), so that on a busy machine it runs after the threads that kept theirs and does not
// preempt them when it wakes. False when the system refused either.
bool lowerThreadPriority(int by);

// While it lives, the thread that made it runs under SCHED_FIFO at `priority` (1-99): woken, it preempts every
// ordinary thread at once, as a robot's control loop does, so that a solve, a trajectory or a frame sharing its
// core never delays a tick. Where the system refuses (no CAP_SYS_NICE and RLIMIT_RTPRIO below `priority`) the
// thread keeps its policy and granted() is false. The destructor restores the policy the thread had.
class RealtimePriority {
 public:
  explicit RealtimePriority(int priority);
  ~RealtimePriority();
  RealtimePriority(const RealtimePriority&) = delete;
  RealtimePriority& operator=(const RealtimePriority&) = delete;
  bool granted() const { return granted_; }

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
  bool granted_ = false;
};

// A worker's thread runs this much below its owner: the owner is the 500 Hz control loop, which must not wait
// behind a solve or a trajectory that shares its core. An owner under SCHED_FIFO (a RealtimePriority) has its
// jobs run under SCHED_FIFO one priority below its own: after every tick, before every ordinary thread (the
// window's).
inline constexpr int kWorkerNice = 5;

class Worker {
 public:
  // `job` runs in the worker's thread once per submit(), below the owner as submit() finds it (kWorkerNice);
  // `on_start` once, first, in that thread (thread-local settings such as a library's thread count).
  explicit Worker(std::function<void()> job, std::function<void()> on_start = nullptr);
  ~Worker();  // lets a running job finish, then stops the thread
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void submit();       // owner, only while idle(): runs the job once
  bool idle();         // owner: nothing handed over, or the last job done (its outputs are the owner's again)
  void wait();         // owner: blocks until idle()
  double lastMs();     // owner, while idle(): the wall time of the last job, ms

 private:
  void loop(const std::function<void()>& on_start);

  std::function<void()> job_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool pending_ = false, stop_ = false;  // guarded by mutex_
  int owner_fifo_ = 0;                   // guarded by mutex_: the owner's SCHED_FIFO priority at submit(), 0 if none
  double last_ms_ = 0;                   // guarded by mutex_
  std::thread thread_;                   // last: starts once the rest is constructed
};

}  // namespace stylewalk::io
